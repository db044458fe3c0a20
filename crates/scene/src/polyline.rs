//! Polyline simplification, shared by the 3D ribbons (trail, reference path) and the live plots: leave out the
//! points a line can do without while staying within a tolerance of every point it was given. The software
//! rasterisers this project runs on in CI pay per triangle, and both kinds of line are mostly smooth.

/// How many points ahead one chord may reach; bounds the cost at O(len × `LOOKAHEAD`).
const LOOKAHEAD: usize = 64;

/// The indices (ascending) of the points to keep out of `len`: the first, the last, and, greedily from each
/// kept point, the farthest one (up to 64 ahead) such that every point skipped lies within `tolerance` of the
/// chord between them. `distance(a, b, k)` is the distance of point `k` from the segment from point `a` to
/// point `b`, in whatever units `tolerance` is in.
pub fn simplify(
    len: usize,
    tolerance: f64,
    distance: impl Fn(usize, usize, usize) -> f64,
) -> Vec<usize> {
    if len == 0 {
        return Vec::new();
    }
    let mut kept = vec![0];
    let mut anchor = 0;
    while anchor + 1 < len {
        let mut end = anchor + 1;
        for candidate in anchor + 2..=(anchor + LOOKAHEAD).min(len - 1) {
            if (anchor + 1..candidate).any(|k| distance(anchor, candidate, k) > tolerance) {
                break;
            }
            end = candidate;
        }
        kept.push(end);
        anchor = end;
    }
    kept
}

/// Distance from `p` to the segment from `a` to `b`, in the plane.
pub fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let chord = [b[0] - a[0], b[1] - a[1]];
    let rel = [p[0] - a[0], p[1] - a[1]];
    let length_sq = chord[0] * chord[0] + chord[1] * chord[1];
    let t = if length_sq > 0.0 {
        ((rel[0] * chord[0] + rel[1] * chord[1]) / length_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (rel[0] - t * chord[0]).hypot(rel[1] - t * chord[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simplify_points(points: &[[f64; 2]], tolerance: f64) -> Vec<[f64; 2]> {
        simplify(points.len(), tolerance, |a, b, k| {
            segment_distance(points[k], points[a], points[b])
        })
        .into_iter()
        .map(|i| points[i])
        .collect()
    }

    fn distance_to(line: &[[f64; 2]], p: [f64; 2]) -> f64 {
        line.windows(2)
            .map(|w| segment_distance(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_straight_run_keeps_its_ends_and_one_point_per_lookahead() {
        let points: Vec<[f64; 2]> = (0..1000).map(|i| [i as f64, 2.0 * i as f64]).collect();
        let kept = simplify_points(&points, 0.01);
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
        assert_eq!(kept.len(), 1 + 999_usize.div_ceil(LOOKAHEAD));
    }

    #[test]
    fn corners_and_curves_stay_within_the_tolerance() {
        let mut points: Vec<[f64; 2]> = (0..50).map(|i| [i as f64 * 0.02, 0.0]).collect();
        points.extend((0..50).map(|i| [1.0, i as f64 * 0.02]));
        points.extend((0..157).map(|i| {
            let a = i as f64 * 0.04;
            [1.0 + 0.5 * a.cos(), 1.5 + 0.5 * a.sin()]
        }));
        let kept = simplify_points(&points, 0.001);
        for p in &points {
            assert!(distance_to(&kept, *p) <= 0.001 + 1e-12, "{p:?}");
        }
        // The corner stays; a 0.5 m circle needs a point about every 6 cm to stay within 1 mm.
        assert!(kept.contains(&[1.0, 0.0]));
        assert!(
            kept.len() < points.len() / 2,
            "{} of {}",
            kept.len(),
            points.len()
        );
        assert!(kept.len() > 157 / 4);
    }

    #[test]
    fn a_zero_tolerance_keeps_every_bend() {
        let zigzag: Vec<[f64; 2]> = (0..20).map(|i| [i as f64, (i % 2) as f64]).collect();
        assert_eq!(simplify_points(&zigzag, 0.0), zigzag);
        assert!(simplify_points(&zigzag, 1.0).len() < zigzag.len());
    }

    #[test]
    fn tiny_inputs_pass_through() {
        assert!(simplify_points(&[], 0.1).is_empty());
        assert_eq!(simplify_points(&[[1.0, 2.0]], 0.1), vec![[1.0, 2.0]]);
        let two = [[0.0, 0.0], [1.0, 1.0]];
        assert_eq!(simplify_points(&two, 0.1), two.to_vec());
    }
}
