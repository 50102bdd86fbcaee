//! What of an animation's frames does not move: the items every frame draws alike, lifted out
//! into a layer drawn once beneath the frames and one drawn once above them (LaTeX's
//! `animate` stacks them per frame). Exact: an item is lifted only where no moving item it
//! overlaps would change places with it, so every frame composites to the drawing it was.

use glam::Vec2;

use super::drawing::{Drawing, Item, PathSegment};

/// An animation's frames as a layer beneath, a layer above, and what moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Layers {
    /// Drawn once, beneath every frame (the background, the space axes, …).
    pub under: Drawing,
    /// Drawn once, above every frame (fixed labels over moving lines).
    pub over: Drawing,
    /// Each frame without what the two layers hold, over a transparent background.
    pub frames: Vec<Drawing>,
}

/// Splits `drawings` (one animation's frames, all of one size) into their fixed layers and
/// what moves; `None` for no frames. Items equal in every frame are fixed; a fixed item goes
/// beneath when no moving item drawn before it overlaps it in any frame, above when none drawn
/// after it does, and stays in the frames otherwise. Overlap is of bounding boxes, so the
/// test errs towards keeping items in the frames.
pub fn split_layers(drawings: &[Drawing]) -> Option<Layers> {
    let first = drawings.first()?;
    let boxes: Vec<Vec<Rect>> = drawings
        .iter()
        .map(|d| d.items.iter().map(|(_, item)| bounds(item, d)).collect())
        .collect();
    // For each item of the first frame, its index in every frame, where every frame draws it
    // and the fixed items so far keep their order.
    let mut last = vec![None::<usize>; drawings.len()];
    let places: Vec<Option<Vec<usize>>> = first
        .items
        .iter()
        .map(|item| {
            let at: Option<Vec<usize>> = drawings
                .iter()
                .zip(&last)
                .map(|(d, l)| {
                    let from = l.map_or(0, |l| l + 1);
                    d.items[from..]
                        .iter()
                        .position(|other| other == item)
                        .map(|i| from + i)
                })
                .collect();
            if let Some(at) = &at {
                last = at.iter().map(|&i| Some(i)).collect();
            }
            at
        })
        .collect();
    let side = settle(drawings, &boxes, &places);
    let (mut under, mut over) = (empty_like(first), empty_like(first));
    for (item, s) in first.items.iter().zip(&side) {
        match s {
            Some(Side::Under) => under.items.push(item.clone()),
            Some(Side::Over) => over.items.push(item.clone()),
            None => {}
        }
    }
    let frames = drawings
        .iter()
        .enumerate()
        .map(|(f, d)| {
            let mut lifted = vec![false; d.items.len()];
            for (p, s) in places.iter().zip(&side) {
                if let (Some(at), Some(_)) = (p, s) {
                    lifted[at[f]] = true;
                }
            }
            let mut frame = empty_like(d);
            frame.items = d
                .items
                .iter()
                .zip(&lifted)
                .filter(|(_, l)| !**l)
                .map(|(item, _)| item.clone())
                .collect();
            frame
        })
        .collect();
    Some(Layers {
        under,
        over,
        frames,
    })
}

/// Where each fixed item goes (`None`: it stays in the frames). Settled when a pass changes
/// nothing: an item sent to the frames stays there, so the moving items only grow.
fn settle(
    drawings: &[Drawing],
    boxes: &[Vec<Rect>],
    places: &[Option<Vec<usize>>],
) -> Vec<Option<Side>> {
    let mut side: Vec<Option<Side>> = places
        .iter()
        .map(|p| p.as_ref().map(|_| Side::Under))
        .collect();
    loop {
        let mut fixed: Vec<Vec<bool>> = drawings
            .iter()
            .map(|d| vec![false; d.items.len()])
            .collect();
        for (p, s) in places.iter().zip(&side) {
            if let (Some(at), Some(_)) = (p, s) {
                for (f, &i) in at.iter().enumerate() {
                    fixed[f][i] = true;
                }
            }
        }
        let mut changed = false;
        for k in 0..places.len() {
            let (Some(at), Some(current)) = (&places[k], side[k]) else {
                continue;
            };
            let meets_moving = |before: bool| {
                drawings.iter().enumerate().any(|(f, d)| {
                    let me = &boxes[f][at[f]];
                    let range = if before {
                        0..at[f]
                    } else {
                        at[f] + 1..d.items.len()
                    };
                    range
                        .into_iter()
                        .any(|i| !fixed[f][i] && boxes[f][i].meets(me))
                })
            };
            // Beneath, an item would change places with a fixed one above that came before it.
            let after_over = (0..k).any(|j| {
                side[j] == Some(Side::Over)
                    && places[j]
                        .as_ref()
                        .is_some_and(|pj| boxes[0][pj[0]].meets(&boxes[0][at[0]]))
            });
            let wanted = if !meets_moving(true) && !after_over {
                Some(Side::Under)
            } else if !meets_moving(false) {
                Some(Side::Over)
            } else {
                None
            };
            if wanted != Some(current) {
                side[k] = wanted;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    side
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Under,
    Over,
}

fn empty_like(d: &Drawing) -> Drawing {
    Drawing {
        width: d.width,
        height: d.height,
        typeface: d.typeface,
        items: Vec::new(),
    }
}

/// An axis-aligned box, pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    min: Vec2,
    max: Vec2,
}

impl Rect {
    fn of(points: impl IntoIterator<Item = Vec2>, pad: f32) -> Rect {
        let mut r = Rect {
            min: Vec2::splat(f32::INFINITY),
            max: Vec2::splat(f32::NEG_INFINITY),
        };
        for p in points {
            r.min = r.min.min(p);
            r.max = r.max.max(p);
        }
        Rect {
            min: r.min - Vec2::splat(pad),
            max: r.max + Vec2::splat(pad),
        }
    }

    fn meets(&self, other: &Rect) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }
}

/// Where an item can put ink, generously (text by a wide estimate of its advance).
fn bounds(item: &Item, drawing: &Drawing) -> Rect {
    // A pixel more all round for anti-aliasing.
    const AA: f32 = 1.0;
    match item {
        Item::Background(_) => Rect {
            min: Vec2::ZERO,
            max: Vec2::new(drawing.width as f32, drawing.height as f32),
        },
        Item::Polygon { points, edge, .. } => {
            Rect::of(points.iter().copied(), edge.unwrap_or(0.0) / 2.0 + AA)
        }
        Item::Stroke { points, width, .. } => Rect::of(points.iter().copied(), width / 2.0 + AA),
        Item::Shaded { points, .. } => Rect::of(points.iter().copied(), AA),
        Item::Text {
            text,
            x,
            baseline,
            size,
            anchor,
            halo,
            ..
        } => {
            // No glyph of the label faces is wider than its size; ascent and descent stay
            // within 1.2 sizes of the line.
            let advance = size * text.chars().count() as f32;
            let left = match anchor {
                super::drawing::Anchor::Start => *x,
                super::drawing::Anchor::Middle => x - advance / 2.0,
            };
            let pad = halo.map_or(0.0, |h| h.width / 2.0) + AA;
            Rect::of(
                [
                    Vec2::new(left, baseline - 1.2 * size),
                    Vec2::new(left + advance, baseline + 0.6 * size),
                ],
                pad,
            )
        }
        Item::Outline { path, halo, .. } => {
            let points = path.iter().flat_map(|s| match *s {
                PathSegment::Move(p) | PathSegment::Line(p) => vec![p],
                PathSegment::Quad(c, p) => vec![c, p],
                PathSegment::Cubic(a, b, p) => vec![a, b, p],
                PathSegment::Close => vec![],
            });
            Rect::of(points, halo.map_or(0.0, |h| h.width / 2.0) + AA)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drawing::{Anchor, Layer};
    use rotviz_core::figure::{Color, Typeface};

    fn stroke(from: (f32, f32), to: (f32, f32)) -> (Layer, Item) {
        (
            Layer::Visible,
            Item::Stroke {
                points: vec![Vec2::new(from.0, from.1), Vec2::new(to.0, to.1)],
                color: Color([0.0, 0.0, 0.0, 1.0]),
                alpha: 1.0,
                width: 2.0,
                dash: None,
            },
        )
    }

    fn label(text: &str, x: f32, y: f32) -> (Layer, Item) {
        (
            Layer::Text,
            Item::Text {
                text: text.into(),
                x,
                baseline: y,
                line_middle: y - 5.0,
                size: 10.0,
                color: Color([0.0, 0.0, 0.0, 1.0]),
                anchor: Anchor::Start,
                halo: None,
            },
        )
    }

    fn drawing(items: Vec<(Layer, Item)>) -> Drawing {
        Drawing {
            width: 200,
            height: 100,
            typeface: Typeface::Sans,
            items,
        }
    }

    /// Frame f as the layers composite it: beneath, the frame, above.
    fn composite(layers: &Layers, f: usize) -> Vec<(Layer, Item)> {
        let mut items = layers.under.items.clone();
        items.extend(layers.frames[f].items.iter().cloned());
        items.extend(layers.over.items.iter().cloned());
        items
    }

    /// Every two items that overlap keep their order (what makes the composite the frame).
    fn same_picture(original: &Drawing, composited: &[(Layer, Item)]) {
        assert_eq!(original.items.len(), composited.len());
        let place = |item: &(Layer, Item)| composited.iter().position(|c| c == item).unwrap();
        for (i, a) in original.items.iter().enumerate() {
            for b in &original.items[i + 1..] {
                if bounds(&a.1, original).meets(&bounds(&b.1, original)) {
                    assert!(place(a) < place(b), "{a:?} and {b:?} changed places");
                }
            }
        }
    }

    #[test]
    fn fixed_items_go_beneath_or_above_and_every_frame_composites_to_itself() {
        let background = (Layer::Background, Item::Background(Color([1.0; 4])));
        // The space axis, far from what moves: beneath. A label drawn after the moving line
        // it sits on: above. A fixed line crossed by moving lines drawn before and after it:
        // in the frames.
        let axis = stroke((150.0, 90.0), (190.0, 90.0));
        let crossed = stroke((0.0, 50.0), (100.0, 50.0));
        let frames: Vec<Drawing> = (0..4)
            .map(|k| {
                let y = 10.0 + 20.0 * k as f32;
                drawing(vec![
                    background.clone(),
                    stroke((50.0, 0.0), (50.0, y + 60.0)),
                    crossed.clone(),
                    axis.clone(),
                    stroke((20.0, y), (90.0, y + 5.0)),
                    label("z", 48.0, 30.0),
                ])
            })
            .collect();
        let layers = split_layers(&frames).unwrap();
        assert_eq!(layers.under.items, vec![background.clone(), axis.clone()]);
        assert_eq!(layers.over.items, vec![label("z", 48.0, 30.0)]);
        for (f, frame) in frames.iter().enumerate() {
            assert_eq!(layers.frames[f].items.len(), 3, "frame {f}");
            assert!(layers.frames[f].items.contains(&crossed));
            same_picture(frame, &composite(&layers, f));
        }
        // One frame alone: everything is fixed and nothing moves.
        let alone = split_layers(&frames[..1]).unwrap();
        assert!(alone.frames[0].items.is_empty());
        assert!(split_layers(&[]).is_none());
    }
}
