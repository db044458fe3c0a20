//! Which pixels of the window image a frame paints: shapes in, regions out, no GPU object. The damage planner
//! repaints only where egui's shapes (or the scene's rectangle) changed since the last frame; the full planner
//! repaints everything, every frame (`MECANUM_FULL_REPAINT=1`, and the reference the tests compare against).

use super::damage::{self, PixelRect};
use egui::epaint::ClippedShape;

/// At most this many separately painted rectangles per frame; more are merged.
pub const MAX_REGIONS: usize = 8;

/// What a frame brings to the planner.
#[derive(Debug, Clone, Copy)]
pub struct FrameFacts<'a> {
    /// egui's shapes, in paint order.
    pub shapes: &'a [ClippedShape],
    /// Physical pixels per point.
    pub pixels_per_point: f32,
    /// The window image's size, pixels.
    pub size_px: [u32; 2],
    /// Where the scene goes, cut to the window.
    pub scene_px: Option<PixelRect>,
    /// The scene is drawn anew this frame.
    pub scene_changed: bool,
    /// Nothing of the last frame's pixels can stay: the window image was made anew, or egui's font atlas
    /// changed (a glyph moved, so any text may look different).
    pub nothing_kept: bool,
}

/// The regions to paint, disjoint, inside the window; and whether they are the whole window.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RepaintPlan {
    /// Disjoint rectangles.
    pub regions: Vec<PixelRect>,
    /// They are the whole window.
    pub full: bool,
}

/// Decides what a frame repaints.
pub trait RepaintPlanner {
    /// The plan for this frame (the planner remembers what it needs of it for the next).
    fn plan(&mut self, frame: &FrameFacts<'_>) -> RepaintPlan;
}

fn whole(size_px: [u32; 2]) -> RepaintPlan {
    RepaintPlan {
        regions: PixelRect::full(size_px).into_iter().collect(),
        full: true,
    }
}

/// Every frame painted whole.
#[derive(Debug, Default)]
pub struct FullRepaint;

impl RepaintPlanner for FullRepaint {
    fn plan(&mut self, frame: &FrameFacts<'_>) -> RepaintPlan {
        whole(frame.size_px)
    }
}

struct Previous {
    shapes: Vec<ClippedShape>,
    pixels_per_point: f32,
    scene_px: Option<PixelRect>,
}

/// Repaints where the shapes covering a pixel differ from the last frame's, and the scene's rectangle when
/// the scene changed or moved (see [`damage::changed_regions`]).
#[derive(Default)]
pub struct DamagePlanner {
    previous: Option<Previous>,
}

impl RepaintPlanner for DamagePlanner {
    fn plan(&mut self, frame: &FrameFacts<'_>) -> RepaintPlan {
        let plan = match &self.previous {
            Some(previous)
                if !frame.nothing_kept && previous.pixels_per_point == frame.pixels_per_point =>
            {
                let mut regions = damage::changed_regions(
                    &previous.shapes,
                    frame.shapes,
                    frame.pixels_per_point,
                    frame.size_px,
                );
                if previous.scene_px != frame.scene_px {
                    regions.extend(previous.scene_px);
                    regions.extend(frame.scene_px);
                } else if frame.scene_changed {
                    regions.extend(frame.scene_px);
                }
                let screen = PixelRect::full(frame.size_px);
                let mut regions = damage::disjoint(regions, MAX_REGIONS);
                regions.retain(|r| screen.is_some_and(|s| r.intersects(&s)));
                RepaintPlan {
                    regions,
                    full: false,
                }
            }
            _ => whole(frame.size_px),
        };
        self.previous = Some(Previous {
            shapes: frame.shapes.to_vec(),
            pixels_per_point: frame.pixels_per_point,
            scene_px: frame.scene_px,
        });
        plan
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect_shape(x: f32, colour: egui::Color32) -> ClippedShape {
        let rect = egui::Rect::from_min_size(egui::pos2(x, 10.0), egui::vec2(20.0, 20.0));
        ClippedShape::new(
            egui::Rect::EVERYTHING,
            egui::Shape::rect_filled(rect, 0.0, colour),
        )
    }

    fn facts<'a>(shapes: &'a [ClippedShape], scene_changed: bool) -> FrameFacts<'a> {
        FrameFacts {
            shapes,
            pixels_per_point: 1.0,
            size_px: [200, 100],
            scene_px: PixelRect::new([100, 0], [100, 100]),
            scene_changed,
            nothing_kept: false,
        }
    }

    #[test]
    fn the_first_frame_is_whole_then_only_what_changed_is_painted() {
        let mut planner = DamagePlanner::default();
        let a = [rect_shape(10.0, egui::Color32::RED)];
        assert!(planner.plan(&facts(&a, true)).full);
        let same = planner.plan(&facts(&a, false));
        assert!(!same.full && same.regions.is_empty(), "{same:?}");
        let b = [rect_shape(10.0, egui::Color32::BLUE)];
        let changed = planner.plan(&facts(&b, false));
        assert_eq!(changed.regions.len(), 1, "{changed:?}");
        let r = changed.regions[0];
        assert!(r.min[0] <= 10 && r.max[0] >= 30 && r.min[1] <= 10 && r.max[1] >= 30);
        assert!(r.max[0] <= 100, "not the scene: {r:?}");
        let scene = planner.plan(&facts(&b, true));
        assert_eq!(
            scene.regions,
            vec![PixelRect::new([100, 0], [100, 100]).expect("rect")]
        );
    }

    #[test]
    fn a_new_atlas_or_scale_repaints_everything_and_the_full_planner_always_does() {
        let mut planner = DamagePlanner::default();
        let a = [rect_shape(10.0, egui::Color32::RED)];
        planner.plan(&facts(&a, false));
        let mut lost = facts(&a, false);
        lost.nothing_kept = true;
        assert!(planner.plan(&lost).full);
        let mut scaled = facts(&a, false);
        scaled.pixels_per_point = 2.0;
        assert!(planner.plan(&scaled).full);
        assert!(FullRepaint.plan(&facts(&a, false)).full);
    }
}
