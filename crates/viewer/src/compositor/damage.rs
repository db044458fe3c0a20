//! Damage tracking: which pixels of the window can differ between two frames of egui shapes.
//!
//! egui redraws its whole output every frame, and on a software rasteriser a frame pays for every triangle
//! and every shaded pixel. Between two frames usually only the time label changes (and the plots, when a
//! sample arrives). A pixel whose covering shapes are the same, in the same order, as last frame keeps its
//! colour, so only the pixels under changed shapes need painting again (docs/PERFORMANCE.md has the numbers).

use egui::epaint::ClippedShape;
use egui::{Rect, pos2};

/// An axis-aligned rectangle of physical pixels, `min` inclusive and `max` exclusive; never empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// Left and top edge, physical pixels from the window's top-left corner.
    pub min: [u32; 2],
    /// Right and bottom edge (exclusive), physical pixels; each greater than the matching `min`.
    pub max: [u32; 2],
}

impl PixelRect {
    /// The rectangle at `origin` of `size` pixels; `None` when either side is zero.
    pub fn new(origin: [u32; 2], size: [u32; 2]) -> Option<Self> {
        (size[0] > 0 && size[1] > 0).then(|| Self {
            min: origin,
            max: [origin[0] + size[0], origin[1] + size[1]],
        })
    }

    /// The whole of a `size_px` target; `None` for an empty target.
    pub fn full(size_px: [u32; 2]) -> Option<Self> {
        Self::new([0, 0], size_px)
    }

    /// The pixels that `rect` (egui points) touches, grown outwards to whole pixels and cut to the `size_px`
    /// target; `None` when nothing is left.
    pub fn covering(rect: Rect, pixels_per_point: f32, size_px: [u32; 2]) -> Option<Self> {
        if !rect.is_positive() || !rect.is_finite() {
            return None;
        }
        let edge = |v: f32, limit: u32| ((v * pixels_per_point).max(0.0) as u32).min(limit);
        let min = [
            edge(rect.min.x.floor_to(pixels_per_point), size_px[0]),
            edge(rect.min.y.floor_to(pixels_per_point), size_px[1]),
        ];
        let max = [
            edge(rect.max.x.ceil_to(pixels_per_point), size_px[0]),
            edge(rect.max.y.ceil_to(pixels_per_point), size_px[1]),
        ];
        (max[0] > min[0] && max[1] > min[1]).then_some(Self { min, max })
    }

    /// Width and height, pixels.
    pub fn size(&self) -> [u32; 2] {
        [self.max[0] - self.min[0], self.max[1] - self.min[1]]
    }

    /// Number of pixels.
    pub fn area(&self) -> u64 {
        let [w, h] = self.size();
        u64::from(w) * u64::from(h)
    }

    /// Whether the two share at least one pixel.
    pub fn intersects(&self, other: &Self) -> bool {
        self.min[0] < other.max[0]
            && other.min[0] < self.max[0]
            && self.min[1] < other.max[1]
            && other.min[1] < self.max[1]
    }

    /// The pixels both share, if any.
    pub fn intersection(&self, other: &Self) -> Option<Self> {
        let min = [self.min[0].max(other.min[0]), self.min[1].max(other.min[1])];
        let max = [self.max[0].min(other.max[0]), self.max[1].min(other.max[1])];
        (max[0] > min[0] && max[1] > min[1]).then_some(Self { min, max })
    }

    /// The smallest rectangle holding both.
    pub fn union(&self, other: &Self) -> Self {
        Self {
            min: [self.min[0].min(other.min[0]), self.min[1].min(other.min[1])],
            max: [self.max[0].max(other.max[0]), self.max[1].max(other.max[1])],
        }
    }

    /// The pixels of `self` outside `hole`, as up to four disjoint rectangles (bands above and below, then the
    /// pieces left and right of the hole).
    pub fn minus(&self, hole: &Self) -> Vec<Self> {
        if !self.intersects(hole) {
            return vec![*self];
        }
        let mut pieces = Vec::with_capacity(4);
        let [x0, y0] = self.min;
        let [x1, y1] = self.max;
        let top = hole.min[1].max(y0);
        let bottom = hole.max[1].min(y1);
        pieces.push(Self::new([x0, y0], [x1 - x0, top - y0]));
        pieces.push(Self::new([x0, bottom], [x1 - x0, y1 - bottom]));
        let left = hole.min[0].max(x0);
        let right = hole.max[0].min(x1);
        pieces.push(Self::new([x0, top], [left - x0, bottom - top]));
        pieces.push(Self::new([right, top], [x1 - right, bottom - top]));
        pieces.into_iter().flatten().collect()
    }

    /// The same rectangle in egui points.
    pub fn to_points(&self, pixels_per_point: f32) -> Rect {
        let p = |v: u32| v as f32 / pixels_per_point;
        Rect::from_min_max(
            pos2(p(self.min[0]), p(self.min[1])),
            pos2(p(self.max[0]), p(self.max[1])),
        )
    }
}

/// Rounding to the pixel grid in point units.
trait PixelGrid {
    fn floor_to(self, pixels_per_point: f32) -> f32;
    fn ceil_to(self, pixels_per_point: f32) -> f32;
}

impl PixelGrid for f32 {
    fn floor_to(self, pixels_per_point: f32) -> f32 {
        (self * pixels_per_point).floor() / pixels_per_point
    }
    fn ceil_to(self, pixels_per_point: f32) -> f32 {
        (self * pixels_per_point).ceil() / pixels_per_point
    }
}

/// The pixels a shape can touch: its visual bounds (moved by its after-tessellation transform) inside its clip
/// rectangle, grown by one pixel for egui's anti-aliasing feather.
pub fn footprint(
    shape: &ClippedShape,
    pixels_per_point: f32,
    size_px: [u32; 2],
) -> Option<PixelRect> {
    let bounds = shape.transform_after_tessellation * shape.shape.visual_bounding_rect();
    let grown = bounds.expand(1.0 / pixels_per_point);
    PixelRect::covering(grown.intersect(shape.clip_rect), pixels_per_point, size_px)
}

/// The pixels that can differ between a frame of `previous` shapes and one of `current` shapes drawn at the
/// same scale into a target of the same size. The rectangles may overlap; see [`disjoint`].
///
/// Both lists are cut into runs of consecutive shapes that share a clip rectangle (a panel, a plot, a window).
/// When both frames have as many runs, runs are paired in order; otherwise the runs the two share at the start
/// and at the end are paired and the ones between count as changed whole. Paired runs are compared the same way
/// shape by shape (see [`changed_in_sequence`]). Pairing by run keeps a change in one panel (the time label)
/// from making a change of length in another (a plot gaining a tick label) damage everything in between.
pub fn changed_regions(
    previous: &[ClippedShape],
    current: &[ClippedShape],
    pixels_per_point: f32,
    size_px: [u32; 2],
) -> Vec<PixelRect> {
    let mut regions = Vec::new();
    let mut add = |shape: &ClippedShape| {
        if let Some(rect) = footprint(shape, pixels_per_point, size_px) {
            regions.push(rect);
        }
    };
    let old_runs = runs(previous);
    let new_runs = runs(current);
    let (prefix, suffix) = if old_runs.len() == new_runs.len() {
        (old_runs.len(), 0)
    } else {
        let key =
            |shapes: &[ClippedShape], run: &std::ops::Range<usize>| shapes[run.start].clip_rect;
        let same = |(a, b): &(&std::ops::Range<usize>, &std::ops::Range<usize>)| {
            key(previous, a) == key(current, b)
        };
        let prefix = old_runs.iter().zip(&new_runs).take_while(same).count();
        let longest_suffix = old_runs.len().min(new_runs.len()) - prefix;
        let suffix = old_runs
            .iter()
            .rev()
            .zip(new_runs.iter().rev())
            .take(longest_suffix)
            .take_while(same)
            .count();
        (prefix, suffix)
    };
    let paired = old_runs[..prefix].iter().zip(&new_runs[..prefix]).chain(
        old_runs[old_runs.len() - suffix..]
            .iter()
            .zip(&new_runs[new_runs.len() - suffix..]),
    );
    for (a, b) in paired {
        changed_in_sequence(&previous[a.clone()], &current[b.clone()], &mut add);
    }
    for run in &old_runs[prefix..old_runs.len() - suffix] {
        previous[run.clone()].iter().for_each(&mut add);
    }
    for run in &new_runs[prefix..new_runs.len() - suffix] {
        current[run.clone()].iter().for_each(&mut add);
    }
    regions
}

/// Maximal runs of consecutive shapes with the same clip rectangle.
fn runs(shapes: &[ClippedShape]) -> Vec<std::ops::Range<usize>> {
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, shape) in shapes.iter().enumerate() {
        match runs.last_mut() {
            Some(run) if shapes[run.start].clip_rect == shape.clip_rect => run.end = i + 1,
            _ => runs.push(i..i + 1),
        }
    }
    runs
}

/// Calls `add` with every shape of `old` and `new` that can change a pixel: shapes the two share at the start
/// and at the end are unchanged; of the rest, when both have the same number, shapes are compared pairwise and
/// only differing pairs count; otherwise all of them count.
fn changed_in_sequence(
    old: &[ClippedShape],
    new: &[ClippedShape],
    add: &mut impl FnMut(&ClippedShape),
) {
    let prefix = old.iter().zip(new).take_while(|(a, b)| a == b).count();
    let longest_suffix = old.len().min(new.len()) - prefix;
    let suffix = old
        .iter()
        .rev()
        .zip(new.iter().rev())
        .take(longest_suffix)
        .take_while(|(a, b)| a == b)
        .count();
    let old = &old[prefix..old.len() - suffix];
    let new = &new[prefix..new.len() - suffix];
    if old.len() == new.len() {
        for (a, b) in old.iter().zip(new) {
            if a != b {
                add(a);
                add(b);
            }
        }
    } else {
        old.iter().chain(new).for_each(add);
    }
}

/// Merges `rects` until no two overlap (two that overlap become their bounding rectangle), then, while more
/// than `max_rects` are left, merges the pair whose bounding rectangle adds the fewest pixels. Painting shapes
/// once per rectangle is then correct: no pixel is blended twice.
pub fn disjoint(mut rects: Vec<PixelRect>, max_rects: usize) -> Vec<PixelRect> {
    let max_rects = max_rects.max(1);
    loop {
        let mut merged_any = false;
        let mut i = 0;
        while i < rects.len() {
            let mut j = i + 1;
            while j < rects.len() {
                if rects[i].intersects(&rects[j]) {
                    let other = rects.swap_remove(j);
                    rects[i] = rects[i].union(&other);
                    merged_any = true;
                    // The grown rectangle may now overlap ones already passed.
                    j = i + 1;
                } else {
                    j += 1;
                }
            }
            i += 1;
        }
        if merged_any {
            continue;
        }
        if rects.len() <= max_rects {
            return rects;
        }
        let mut best = (0, 1, u64::MAX);
        for i in 0..rects.len() {
            for j in i + 1..rects.len() {
                let added = rects[i].union(&rects[j]).area() - rects[i].area() - rects[j].area();
                if added < best.2 {
                    best = (i, j, added);
                }
            }
        }
        let other = rects.swap_remove(best.1);
        rects[best.0] = rects[best.0].union(&other);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::{Color32, Shape};

    const SIZE: [u32; 2] = [200, 100];

    fn rect_shape(x: f32, y: f32, w: f32, h: f32, color: Color32) -> ClippedShape {
        ClippedShape::new(
            Rect::from_min_max(pos2(0.0, 0.0), pos2(200.0, 100.0)),
            Shape::rect_filled(
                Rect::from_min_size(pos2(x, y), egui::vec2(w, h)),
                0.0,
                color,
            ),
        )
    }

    fn px(x0: u32, y0: u32, x1: u32, y1: u32) -> PixelRect {
        PixelRect {
            min: [x0, y0],
            max: [x1, y1],
        }
    }

    #[test]
    fn identical_frames_have_no_damage() {
        let frame = vec![
            rect_shape(10.0, 10.0, 20.0, 20.0, Color32::RED),
            rect_shape(50.0, 10.0, 20.0, 20.0, Color32::BLUE),
        ];
        assert!(changed_regions(&frame, &frame.clone(), 1.0, SIZE).is_empty());
    }

    #[test]
    fn a_changed_shape_damages_its_old_and_new_place_only() {
        let before = vec![
            rect_shape(10.0, 10.0, 20.0, 20.0, Color32::RED),
            rect_shape(50.0, 10.0, 20.0, 20.0, Color32::BLUE),
            rect_shape(100.0, 10.0, 20.0, 20.0, Color32::GREEN),
        ];
        let mut after = before.clone();
        after[1] = rect_shape(60.0, 40.0, 20.0, 20.0, Color32::BLUE);
        let regions = changed_regions(&before, &after, 1.0, SIZE);
        // Grown by a pixel for the feather.
        assert_eq!(regions, vec![px(49, 9, 71, 31), px(59, 39, 81, 61)]);
    }

    #[test]
    fn an_inserted_shape_damages_only_where_it_lands() {
        let before = vec![
            rect_shape(0.0, 0.0, 10.0, 10.0, Color32::RED),
            rect_shape(20.0, 0.0, 10.0, 10.0, Color32::BLUE),
            rect_shape(40.0, 0.0, 10.0, 10.0, Color32::GREEN),
        ];
        let mut after = before.clone();
        after.insert(1, rect_shape(20.0, 50.0, 10.0, 10.0, Color32::YELLOW));
        // The shapes around it match the shared start and end; their order among themselves is unchanged.
        assert_eq!(
            changed_regions(&before, &after, 1.0, SIZE),
            vec![px(19, 49, 31, 61)]
        );
    }

    #[test]
    fn an_insertion_and_a_change_damage_everything_between_the_shared_ends() {
        let before = vec![
            rect_shape(0.0, 0.0, 10.0, 10.0, Color32::RED),
            rect_shape(20.0, 0.0, 10.0, 10.0, Color32::BLUE),
            rect_shape(40.0, 0.0, 10.0, 10.0, Color32::GREEN),
            rect_shape(60.0, 0.0, 10.0, 10.0, Color32::WHITE),
        ];
        let mut after = before.clone();
        after.insert(1, rect_shape(20.0, 50.0, 10.0, 10.0, Color32::YELLOW));
        after[3] = rect_shape(40.0, 20.0, 10.0, 10.0, Color32::GREEN);
        let regions = changed_regions(&before, &after, 1.0, SIZE);
        // Blue lies between the two changes, so it counts; the shared first and last do not.
        assert!(regions.contains(&px(19, 49, 31, 61)));
        assert!(regions.contains(&px(19, 0, 31, 11)));
        assert!(regions.contains(&px(39, 19, 51, 31)));
        assert!(!regions.iter().any(|r| r.intersects(&px(0, 0, 9, 9))));
        assert!(!regions.iter().any(|r| r.intersects(&px(61, 0, 70, 10))));
    }

    fn in_clip(mut shape: ClippedShape, clip: Rect) -> ClippedShape {
        shape.clip_rect = clip;
        shape
    }

    #[test]
    fn a_change_in_one_clip_run_and_a_length_change_in_another_stay_apart() {
        // Two panels: the first has a label that changes, the second gains a shape.
        let left = Rect::from_min_max(pos2(0.0, 0.0), pos2(100.0, 100.0));
        let right = Rect::from_min_max(pos2(100.0, 0.0), pos2(200.0, 100.0));
        let before = vec![
            in_clip(rect_shape(10.0, 10.0, 5.0, 5.0, Color32::RED), left),
            in_clip(rect_shape(10.0, 50.0, 5.0, 5.0, Color32::RED), left),
            in_clip(rect_shape(10.0, 80.0, 5.0, 5.0, Color32::RED), left),
            in_clip(rect_shape(150.0, 10.0, 5.0, 5.0, Color32::BLUE), right),
        ];
        let mut after = before.clone();
        after[0] = in_clip(rect_shape(10.0, 10.0, 5.0, 5.0, Color32::GREEN), left);
        after.push(in_clip(
            rect_shape(150.0, 80.0, 5.0, 5.0, Color32::BLUE),
            right,
        ));
        let regions = changed_regions(&before, &after, 1.0, SIZE);
        assert_eq!(
            regions,
            vec![px(9, 9, 16, 16), px(9, 9, 16, 16), px(149, 79, 156, 86)]
        );
    }

    #[test]
    fn a_run_that_appears_is_damaged_whole() {
        let left = Rect::from_min_max(pos2(0.0, 0.0), pos2(100.0, 100.0));
        let popup = Rect::from_min_max(pos2(40.0, 40.0), pos2(80.0, 80.0));
        let before = vec![in_clip(
            rect_shape(10.0, 10.0, 5.0, 5.0, Color32::RED),
            left,
        )];
        let mut after = before.clone();
        after.push(in_clip(
            rect_shape(45.0, 45.0, 10.0, 10.0, Color32::WHITE),
            popup,
        ));
        assert_eq!(
            changed_regions(&before, &after, 1.0, SIZE),
            vec![px(44, 44, 56, 56)]
        );
    }

    #[test]
    fn a_removed_shape_damages_where_it_was() {
        let before = vec![
            rect_shape(0.0, 0.0, 10.0, 10.0, Color32::RED),
            rect_shape(20.0, 20.0, 10.0, 10.0, Color32::BLUE),
        ];
        let after = vec![before[0].clone()];
        assert_eq!(
            changed_regions(&before, &after, 1.0, SIZE),
            vec![px(19, 19, 31, 31)]
        );
    }

    #[test]
    fn footprints_follow_the_scale_factor_and_the_clip_rectangle() {
        let mut shape = rect_shape(10.0, 10.0, 20.0, 20.0, Color32::RED);
        assert_eq!(footprint(&shape, 2.0, [400, 200]), Some(px(19, 19, 61, 61)));
        shape.clip_rect = Rect::from_min_max(pos2(0.0, 0.0), pos2(15.25, 100.0));
        // Clip edge at 30.5 px rounds out to 31.
        assert_eq!(footprint(&shape, 2.0, [400, 200]), Some(px(19, 19, 31, 61)));
        shape.clip_rect = Rect::from_min_max(pos2(100.0, 0.0), pos2(120.0, 100.0));
        assert_eq!(footprint(&shape, 2.0, [400, 200]), None);
    }

    #[test]
    fn disjoint_merges_overlaps_transitively() {
        let rects = vec![
            px(0, 0, 10, 10),
            px(50, 50, 60, 60),
            px(5, 5, 20, 20),
            px(18, 18, 55, 52),
        ];
        assert_eq!(disjoint(rects, 8), vec![px(0, 0, 60, 60)]);
    }

    #[test]
    fn disjoint_keeps_separate_rectangles_and_caps_their_number() {
        let rects = vec![px(0, 0, 10, 10), px(100, 0, 110, 10), px(12, 0, 20, 10)];
        let kept = disjoint(rects.clone(), 8);
        assert_eq!(kept.len(), 3);
        let capped = disjoint(rects, 2);
        assert_eq!(capped.len(), 2);
        // The two near each other merge, the far one stays alone.
        assert!(capped.contains(&px(0, 0, 20, 10)));
        assert!(capped.contains(&px(100, 0, 110, 10)));
        for (i, a) in capped.iter().enumerate() {
            for b in &capped[i + 1..] {
                assert!(!a.intersects(b));
            }
        }
    }

    #[test]
    fn minus_leaves_the_frame_around_a_hole() {
        let outer = px(0, 0, 100, 100);
        let pieces = outer.minus(&px(20, 30, 60, 70));
        assert_eq!(
            pieces.iter().map(PixelRect::area).sum::<u64>(),
            10_000 - 1_600
        );
        for (i, a) in pieces.iter().enumerate() {
            assert!(!a.intersects(&px(20, 30, 60, 70)));
            for b in &pieces[i + 1..] {
                assert!(!a.intersects(b));
            }
        }
        assert_eq!(outer.minus(&px(0, 0, 100, 100)), vec![]);
        assert_eq!(outer.minus(&px(200, 0, 300, 10)), vec![outer]);
        assert_eq!(
            outer.intersection(&px(50, 90, 300, 300)),
            Some(px(50, 90, 100, 100))
        );
        assert_eq!(outer.intersection(&px(100, 0, 300, 300)), None);
    }
}
