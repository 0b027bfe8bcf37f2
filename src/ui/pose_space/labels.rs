//! Placing the sample labels of a canvas: each label beside its dot, never over another label, an axis
//! tick or a dot, and always inside the canvas; a label with no free place is left out (its sample
//! still has its tooltip).
//!
//! Greedy: labels are placed in the order given (the caller puts the ones that carry a weight first),
//! each at the first free candidate of a fixed list around its anchor: right, left, then stepping up
//! and down on both sides (where samples projected onto one point stack their labels), then centred
//! above and below. Cheap enough for [`super::MAX_LABELS`] labels every frame.

use egui::{Pos2, Rect, Vec2};

/// Space between a dot's centre and its label (points).
const OFFSET: f32 = 7.0;

/// Space between stacked candidates (points), beyond the label's height.
const STEP_GAP: f32 = 2.0;

/// Candidate steps up and down tried on each side.
const STACK: i32 = 8;

/// The rectangles a label of `size` anchored at `anchor` may take, in order of preference.
pub fn candidates(anchor: Pos2, size: Vec2) -> Vec<Rect> {
    let mut out = Vec::with_capacity(4 * STACK as usize + 4);
    let step = size.y + STEP_GAP;
    let right = |dy: f32| {
        Rect::from_min_size(
            Pos2::new(anchor.x + OFFSET, anchor.y - size.y / 2.0 + dy),
            size,
        )
    };
    let left = |dy: f32| {
        Rect::from_min_size(
            Pos2::new(anchor.x - OFFSET - size.x, anchor.y - size.y / 2.0 + dy),
            size,
        )
    };
    out.push(right(0.0));
    out.push(left(0.0));
    for k in 1..=STACK {
        for dy in [-step * k as f32, step * k as f32] {
            out.push(right(dy));
            out.push(left(dy));
        }
    }
    for dy in [-(OFFSET + size.y / 2.0), OFFSET + size.y / 2.0] {
        out.push(Rect::from_center_size(anchor + Vec2::new(0.0, dy), size));
    }
    out
}

/// Places labels of `sizes` at `anchors` (pairs by index) inside `bounds`, off `obstacles` and off one
/// another; `None` for a label with no free place. Rectangles closer than `gap` points count as
/// overlapping.
pub fn place_labels(
    anchors: &[Pos2],
    sizes: &[Vec2],
    bounds: Rect,
    obstacles: &[Rect],
    gap: f32,
) -> Vec<Option<Rect>> {
    let mut placed: Vec<Rect> = Vec::with_capacity(anchors.len());
    anchors
        .iter()
        .zip(sizes)
        .map(|(&anchor, &size)| {
            let free = |r: &Rect| {
                bounds.contains_rect(*r)
                    && !placed.iter().any(|p| p.expand(gap).intersects(*r))
                    && !obstacles.iter().any(|o| o.expand(gap).intersects(*r))
            };
            let chosen = candidates(anchor, size).into_iter().find(free);
            if let Some(r) = chosen {
                placed.push(r);
            }
            chosen
        })
        .collect()
}

/// Whether any two of `rects` overlap (by more than a hair), for tests and debugging.
pub fn any_overlap(rects: &[Rect]) -> bool {
    rects.iter().enumerate().any(|(i, a)| {
        rects[i + 1..]
            .iter()
            .any(|b| a.shrink(0.01).intersects(b.shrink(0.01)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn coincident_anchors_get_stacked_labels_inside_the_bounds() {
        let bounds = Rect::from_min_size(pos2(0.0, 0.0), Vec2::new(200.0, 120.0));
        let anchors = vec![pos2(195.0, 5.0); 6];
        let sizes = vec![Vec2::new(50.0, 11.0); 6];
        let tick = Rect::from_min_size(pos2(140.0, 0.0), Vec2::new(20.0, 12.0));
        let placed = place_labels(&anchors, &sizes, bounds, &[tick], 1.0);
        let rects: Vec<Rect> = placed.iter().flatten().copied().collect();
        assert_eq!(rects.len(), 6, "{placed:?}");
        assert!(rects.iter().all(|r| bounds.contains_rect(*r)));
        assert!(rects.iter().all(|r| !r.intersects(tick)));
        assert!(!any_overlap(&rects));
    }

    #[test]
    fn a_label_with_no_room_is_left_out() {
        let bounds = Rect::from_min_size(pos2(0.0, 0.0), Vec2::new(30.0, 30.0));
        let placed = place_labels(
            &[pos2(15.0, 15.0)],
            &[Vec2::new(80.0, 11.0)],
            bounds,
            &[],
            1.0,
        );
        assert_eq!(placed, vec![None]);
    }
}
