//! The live plots' lines stay continuous and thin through a step, a spike and a steep ramp: drawn by egui_plot
//! through this project's thinning (`ui::plots::line`) and rendered by egui-wgpu, the line's pixels must form one
//! connected stroke with no filled area wider than the line (egui_plot's band aggregation drew a solid wedge at
//! every jump and broke steep stretches into dashes).

use egui_kittest::Harness;
use egui_plot::Plot;
use mecanum_mrac::viewer::ui::plots::{Resolution, line};

const BLUE: egui::Color32 = egui::Color32::from_rgb(0, 0, 255);

/// 0.05 s samples over 30 s: a step at 5 s, a one-sample spike at 12 s, a steep ramp from 20 to 20.3 s.
fn series() -> Vec<[f64; 2]> {
    (0..600)
        .map(|k| {
            let t = k as f64 * 0.05;
            let v = if t < 5.0 {
                0.0
            } else if (t - 12.0).abs() < 1e-9 {
                9.0
            } else if t < 20.0 {
                2.0
            } else if t < 20.3 {
                2.0 + (t - 20.0) / 0.3 * 5.0
            } else {
                7.0 - (t - 20.3) * 0.2
            };
            [t, v]
        })
        .collect()
}

fn render(width: f32, height: f32) -> image::RgbaImage {
    let points = series();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(width, height))
        .wgpu()
        .build_ui(move |ui| {
            ui.ctx().set_visuals(egui::Visuals::light());
            Plot::new("lines")
                .show_grid(false)
                .show_axes(false)
                .show_background(false)
                .include_y(-0.5)
                .include_y(9.5)
                .show(ui, |p| {
                    let bounds = p.plot_bounds();
                    let resolution = Resolution {
                        bucket_s: 30.0 / (f64::from(width) / 3.0),
                        units_per_px: [
                            bounds.width() / f64::from(width),
                            bounds.height() / f64::from(height),
                        ],
                    };
                    p.line(line("v".to_string(), &points, resolution).color(BLUE));
                });
        });
    harness.run();
    harness.run();
    harness.render().expect("rendered")
}

/// Pixels clearly of the line: blue well above red and green.
fn mask(img: &image::RgbaImage) -> Vec<Vec<bool>> {
    (0..img.height())
        .map(|y| {
            (0..img.width())
                .map(|x| {
                    let [r, g, b, _] = img.get_pixel(x, y).0;
                    i32::from(b) - i32::from(r.max(g)) > 90
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_step_a_spike_and_a_ramp_draw_one_thin_unbroken_line() {
    for (w, h) in [(300.0, 200.0), (180.0, 240.0)] {
        let img = render(w, h);
        let m = mask(&img);
        let (rows, cols) = (m.len(), m[0].len());
        // No filled area: no 4×4 block entirely of line pixels (the stroke is 1.5 px wide).
        for y in 0..rows - 3 {
            for x in 0..cols - 3 {
                let full = (0..4).all(|dy| (0..4).all(|dx| m[y + dy][x + dx]));
                if full {
                    img.save(std::env::temp_dir().join("plot-lines-filled.png"))
                        .ok();
                    panic!("{w}×{h}: a filled area at ({x}, {y})");
                }
            }
        }
        // Continuous: the line's pixels are one 8-connected piece (ignoring specks of 1–2 px).
        let mut seen = vec![vec![false; cols]; rows];
        let mut pieces = Vec::new();
        for y in 0..rows {
            for x in 0..cols {
                if !m[y][x] || seen[y][x] {
                    continue;
                }
                let mut stack = vec![(x, y)];
                seen[y][x] = true;
                let mut size = 0;
                while let Some((px, py)) = stack.pop() {
                    size += 1;
                    for dy in -1i32..=1 {
                        for dx in -1i32..=1 {
                            let (nx, ny) = (px as i32 + dx, py as i32 + dy);
                            if nx >= 0
                                && ny >= 0
                                && (nx as usize) < cols
                                && (ny as usize) < rows
                                && m[ny as usize][nx as usize]
                                && !seen[ny as usize][nx as usize]
                            {
                                seen[ny as usize][nx as usize] = true;
                                stack.push((nx as usize, ny as usize));
                            }
                        }
                    }
                }
                pieces.push(size);
            }
        }
        let real: Vec<usize> = pieces.into_iter().filter(|&s| s > 2).collect();
        if real.len() != 1 {
            img.save(std::env::temp_dir().join("plot-lines-broken.png"))
                .ok();
        }
        assert_eq!(
            real.len(),
            1,
            "{w}×{h}: the line falls into pieces of {real:?} px"
        );
        assert!(
            real[0] > (w as usize),
            "{w}×{h}: the line is drawn ({} px)",
            real[0]
        );
    }
}
