//! Where labels go. Each label has an anchor (an arrow's tip, an arc's middle, a line's end)
//! and a preferred spot the figure asked for (past the tip, along the arrow); candidates lie on
//! rings around the anchor. The chosen one is the cheapest: clear of labels already placed and
//! of the image border (hard), crossing as little of any drawn line as it can, off the body's
//! silhouette, nearer its own anchor than any other, and close to the preferred spot — which
//! moves smoothly with the motion, so a label stays put from frame to frame unless it must
//! move. Every frame is laid out from its own instant alone (frames are drawn in any order, by
//! shards on other machines), so there is no memory of the previous frame to lean on. A label
//! pushed far from its anchor gets a leader line.
//!
//! Units are pixels of a 720-line image (what `Label::offset` is in), y down.

use super::REFERENCE_HEIGHT;
use std::collections::HashMap;
use std::sync::OnceLock;

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::frame::{Color, Frame, HALO_RADIUS, Hidden, Label, Line, Typeface};

/// The search for a free spot: rings this far apart (pixels) round the preferred one, this many
/// (out to 140 px: from a grid of 576 views, 40 rings left 11 labels crossed by a line, 70 leave
/// 3; `tests/layout.rs`).
const SEARCH_STEP: f32 = 2.0;
const SEARCH_RINGS: usize = 70;
/// Where nothing near is free: gaps (pixels) between the anchor and the label's box, ring by
/// ring, of the candidates that are weighed.
const RINGS: [f32; 5] = [3.0, 8.0, 14.0, 24.0, 40.0];
/// Directions tried on each ring: the preferred one, then alternately either side.
const DIRECTIONS: usize = 16;
/// Labels keep this far apart.
const LABEL_PAD: f32 = 2.0;
/// A line this close to a label's box counts as touching it.
const LINE_PAD: f32 = 3.0;
/// A label whose box is farther than this from its anchor gets a leader line (a shorter one
/// would read as a minus sign).
const LEADER_BEYOND: f32 = 20.0;
const HARD: f32 = 1.0e4;
/// A label whose box is nearer another anchor than its own by this much reads as that
/// anchor's.
const AMBIGUITY_MARGIN: f32 = 6.0;

/// The text's ink box at 720p in `typeface`: width, height.
pub(crate) fn label_extent(label: &Label, typeface: Typeface) -> Vec2 {
    if let Some(Ok(math)) = super::math_text(&label.text) {
        return math.extent(label.size);
    }
    Vec2::new(
        text_advance(&label.text, typeface) * label.size,
        1.0 * label.size,
    )
}

/// The advance of `text` in `typeface`, in font sizes.
pub(crate) fn text_advance(text: &str, typeface: Typeface) -> f32 {
    // Every face the binary embeds; in the browser viewer, those its page gave (a face not
    // given is measured in the first one given, and without any, 0.6 of a size a letter).
    static FACES: OnceLock<[Option<ttf_parser::Face<'static>>; Typeface::ALL.len()]> =
        OnceLock::new();
    let faces =
        FACES.get_or_init(|| Typeface::ALL.map(|t| ttf_parser::Face::parse(t.data(), 0).ok()));
    let Some(face) = faces[typeface.index()]
        .as_ref()
        .or_else(|| faces.iter().flatten().next())
    else {
        return 0.6 * text.chars().count() as f32;
    };
    let em = face.units_per_em() as f32;
    text.chars()
        .map(|c| {
            face.glyph_index(c)
                .and_then(|g| face.glyph_hor_advance(g))
                .map_or(0.6, |a| a as f32 / em)
        })
        .sum()
}

/// An axis-aligned box on the screen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenRect {
    /// The corner of least x and y.
    pub min: Vec2,
    /// The corner of greatest x and y.
    pub max: Vec2,
}

impl ScreenRect {
    /// The rectangle of half-size `half` about `centre`.
    pub fn around(centre: Vec2, half: Vec2) -> Self {
        Self {
            min: centre - half,
            max: centre + half,
        }
    }

    /// Grown by `by` on every side.
    pub fn inflate(self, by: f32) -> Self {
        Self {
            min: self.min - Vec2::splat(by),
            max: self.max + Vec2::splat(by),
        }
    }

    /// The area it shares with `other`.
    pub fn overlap_area(&self, other: &ScreenRect) -> f32 {
        let w = self.max.x.min(other.max.x) - self.min.x.max(other.min.x);
        let h = self.max.y.min(other.max.y) - self.min.y.max(other.min.y);
        if w > 0.0 && h > 0.0 { w * h } else { 0.0 }
    }

    /// How far `p` is from the box (0 inside).
    pub fn distance(&self, p: Vec2) -> f32 {
        (p - p.clamp(self.min, self.max)).length()
    }

    /// Whether `p` lies inside.
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// The length of segment a–b inside the box (Liang–Barsky).
    pub fn clipped_length(&self, a: Vec2, b: Vec2) -> f32 {
        let d = b - a;
        let (mut t0, mut t1) = (0.0f32, 1.0f32);
        for (p, q) in [
            (-d.x, a.x - self.min.x),
            (d.x, self.max.x - a.x),
            (-d.y, a.y - self.min.y),
            (d.y, self.max.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return 0.0;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return 0.0;
                }
            }
        }
        (t1 - t0) * d.length()
    }
}

/// A drawn line's piece on the screen, with its half width.
#[derive(Debug, Clone, Copy)]
pub struct ScreenSegment {
    /// One end, pixels.
    pub a: Vec2,
    /// The other end, pixels.
    pub b: Vec2,
    /// Half the drawn width, pixels.
    pub half_width: f32,
    /// The index of the frame's line it belongs to.
    pub line: usize,
}

/// World to 720p pixels; `None` behind the eye.
pub(crate) struct Screen {
    pub view_proj: Mat4,
    pub size: Vec2,
}

impl Screen {
    pub fn new(frame: &Frame, aspect: f32) -> Self {
        Self {
            view_proj: frame.view_projection(aspect),
            size: Vec2::new(REFERENCE_HEIGHT * aspect, REFERENCE_HEIGHT),
        }
    }

    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        let c = self.view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        (c.w > 1e-6).then(|| {
            Vec2::new(
                (c.x / c.w * 0.5 + 0.5) * self.size.x,
                (0.5 - c.y / c.w * 0.5) * self.size.y,
            )
        })
    }
}

/// The frame's lines as screen segments, polylines merged into pieces of at least 4 pixels
/// (a trail's thousands of samples become a few hundred), lines not drawn left out.
pub fn screen_segments(frame: &Frame, aspect: f32) -> Vec<ScreenSegment> {
    let screen = Screen::new(frame, aspect);
    let mut out = Vec::new();
    for (index, line) in frame.lines.iter().enumerate() {
        if line.color.0[3] <= 0.0 {
            continue;
        }
        let half_width = 0.5 * line.width;
        let mut last: Option<Vec2> = None;
        let n = line.points.len();
        for (k, p) in line.points.iter().enumerate() {
            let Some(q) = screen.project(*p) else {
                last = None;
                continue;
            };
            match last {
                None => last = Some(q),
                Some(a) if (q - a).length() >= 4.0 || k + 1 == n => {
                    out.push(ScreenSegment {
                        a,
                        b: q,
                        half_width,
                        line: index,
                    });
                    last = Some(q);
                }
                Some(_) => {}
            }
        }
    }
    out
}

/// Each label's box on the screen, where it is drawn (`None` behind the eye).
pub fn label_rects(frame: &Frame, aspect: f32) -> Vec<Option<ScreenRect>> {
    let screen = Screen::new(frame, aspect);
    frame
        .labels
        .iter()
        .map(|l| {
            screen.project(l.anchor).map(|a| {
                ScreenRect::around(
                    a + Vec2::from(l.offset),
                    0.5 * label_extent(l, frame.typeface),
                )
            })
        })
        .collect()
}

/// The box on the screen (pixels at 720 lines, from the top-left) that holds everything the
/// frame draws: its lines with their widths and arrowheads, its meshes, its labels with their
/// halos, its captions and its overlay; `None` for a frame that draws nothing. The background
/// is not content. `--crop` cuts the image to it.
pub fn content_bounds(frame: &Frame, aspect: f32) -> Option<ScreenRect> {
    let screen = Screen::new(frame, aspect);
    let mut bounds: Option<ScreenRect> = None;
    let mut take = |rect: ScreenRect| {
        bounds = Some(match bounds {
            None => rect,
            Some(b) => ScreenRect {
                min: b.min.min(rect.min),
                max: b.max.max(rect.max),
            },
        });
    };
    for line in frame.lines.iter().filter(|l| l.color.0[3] > 0.0) {
        // An arrowhead reaches its half-width beside the tip.
        let reach = 0.5 * line.width + line.arrow.map_or(0.0, |(_, half)| half);
        for p in line.points.iter().filter_map(|&p| screen.project(p)) {
            take(ScreenRect::around(p, Vec2::splat(reach)));
        }
    }
    for mesh in frame.meshes.iter().filter(|m| m.color.0[3] > 0.0) {
        for p in mesh
            .triangles
            .iter()
            .flatten()
            .filter_map(|&p| screen.project(p))
        {
            take(ScreenRect::around(p, Vec2::ZERO));
        }
    }
    for rect in label_rects(frame, aspect).into_iter().flatten() {
        take(rect.inflate(HALO_RADIUS));
    }
    for caption in &frame.captions {
        let size = Vec2::new(text_advance(&caption.text, frame.typeface), 1.2) * caption.size;
        let min = Vec2::from(caption.position);
        take(ScreenRect {
            min,
            max: min + size,
        });
    }
    for line in &frame.overlay {
        for p in &line.points {
            take(ScreenRect::around(
                p.truncate(),
                Vec2::splat(0.5 * line.width),
            ));
        }
    }
    bounds
}

/// Where the labels of the frame before went, as displacements from their preferred spots (along
/// and across the direction the figure asked for), by text: a label keeps its displacement while
/// that spot stays free, so it does not jump.
pub type LabelMemory = HashMap<String, Vec2>;

/// Each label's key in the memory: its text, and for the second and later labels of the same
/// text (the same axis in several views) the count of those before it.
pub fn memory_keys(frame: &Frame) -> Vec<String> {
    let mut seen: HashMap<&str, usize> = HashMap::new();
    frame
        .labels
        .iter()
        .map(|l| {
            let n = seen.entry(l.text.as_str()).or_insert(0);
            *n += 1;
            if *n == 1 {
                l.text.clone()
            } else {
                format!("{}#{}", l.text, *n - 1)
            }
        })
        .collect()
}

/// A displacement this small gives way to the preferred spot when that is free.
const SETTLE: f32 = 12.0;

/// Places the frame's labels (their `offset`s), in order of `priority`, and adds a leader line
/// for each label that had to go far from its anchor. `memory` holds the frame before's
/// placements (empty for a frame on its own) and is replaced by this frame's.
pub(crate) fn place_labels(frame: &mut Frame, aspect: f32, memory: &mut LabelMemory) {
    let previous = std::mem::take(memory);
    let keys = memory_keys(frame);
    let screen = Screen::new(frame, aspect);
    let segments = screen_segments(frame, aspect);
    let silhouettes = silhouettes(frame, &screen);
    let anchors: Vec<Option<Vec2>> = frame
        .labels
        .iter()
        .map(|l| screen.project(l.anchor))
        .collect();
    let mut order: Vec<usize> = (0..frame.labels.len()).collect();
    order.sort_by_key(|&i| frame.labels[i].priority);
    // Inside the view's part of the image (beside panels, less than all of it).
    let [left, top, right, bottom] = frame.camera.window;
    let border = ScreenRect {
        min: screen.size * Vec2::new(left, top) + Vec2::splat(2.0),
        max: screen.size * Vec2::new(right, bottom) - Vec2::splat(2.0),
    };
    let mut placed: Vec<ScreenRect> = Vec::new();
    let mut leaders = Vec::new();
    // The leader lines chosen so far, as (from, to): later labels keep off them too.
    let mut leader_segments: Vec<(Vec2, Vec2)> = Vec::new();
    for i in order {
        let Some(anchor) = anchors[i] else { continue };
        let label = &frame.labels[i];
        let half = 0.5 * label_extent(label, frame.typeface);
        let asked = Vec2::from(label.preferred_offset);
        let preferred = anchor + asked;
        let base = asked.try_normalize().unwrap_or(Vec2::new(0.0, -1.0));
        // Only what can reach a candidate matters: the lines and anchors near this one.
        let reach_max = asked.length() + RINGS[RINGS.len() - 1] + 2.0 * half.length() + 4.0;
        let region = ScreenRect::around(anchor, Vec2::splat(reach_max));
        let around_label = Surroundings {
            border,
            placed: &placed,
            near: segments
                .iter()
                .filter(|s| {
                    region
                        .inflate(s.half_width + LINE_PAD)
                        .clipped_length(s.a, s.b)
                        > 0.0
                })
                .collect(),
            leader_segments: &leader_segments,
            silhouettes: &silhouettes,
            others: anchors
                .iter()
                .enumerate()
                .filter_map(|(j, a)| a.filter(|a| j != i && (*a - anchor).length() >= 1.0))
                .filter(|a| region.contains(*a))
                .collect(),
            anchor,
            half,
        };
        // Displacements are kept in the frame of the label's direction (along it, across it),
        // so a label on a turning arrow keeps its side of the arrow.
        let (along, across) = (base, base.perp());
        let remembered = previous
            .get(&keys[i])
            .map(|local| along * local.x + across * local.y);
        let (centre, clearance) = around_label.choose(preferred, base, asked, remembered);
        frame.labels[i].offset = (centre - anchor).into();
        let d = centre - preferred;
        memory.insert(keys[i].clone(), Vec2::new(d.dot(along), d.dot(across)));
        placed.push(ScreenRect::around(centre, half));
        if clearance > LEADER_BEYOND {
            leaders.push((i, anchor, centre, half));
            leader_segments.push(leader_ends(anchor, centre, half));
        }
    }
    draw_leaders(frame, &screen, leaders);
}

/// Each mesh's outline on the screen (the convex hull of its projected corners).
fn silhouettes(frame: &Frame, screen: &Screen) -> Vec<Vec<Vec2>> {
    frame
        .meshes
        .iter()
        .map(|m| {
            let points = m
                .triangles
                .iter()
                .flatten()
                .filter_map(|p| screen.project(*p))
                .collect();
            convex_hull(points)
        })
        .collect()
}

/// A faint line from each far-placed label (index, anchor, centre, half-size) to its anchor.
fn draw_leaders(frame: &mut Frame, screen: &Screen, leaders: Vec<(usize, Vec2, Vec2, Vec2)>) {
    for (i, anchor, centre, half) in leaders {
        let (from, to) = leader_ends(anchor, centre, half);
        let label = &frame.labels[i];
        let (Some(from), Some(to)) = (
            unproject(frame, screen, label.anchor, from),
            unproject(frame, screen, label.anchor, to),
        ) else {
            continue;
        };
        let color = label.color;
        frame.lines.push(Line {
            points: vec![from, to],
            color: Color([color.0[0], color.0[1], color.0[2], 0.5 * color.0[3]]),
            width: 0.9,
            dash: None,
            hidden: Hidden::Shown,
            arrow: None,
        });
    }
}

/// What one label's candidate spots are judged against: the image's border, the labels placed
/// before it, the lines and leaders near it, the surfaces and the other anchors.
struct Surroundings<'a> {
    border: ScreenRect,
    placed: &'a [ScreenRect],
    near: Vec<&'a ScreenSegment>,
    leader_segments: &'a [(Vec2, Vec2)],
    silhouettes: &'a [Vec<Vec2>],
    others: Vec<Vec2>,
    anchor: Vec2,
    /// The label's half-size.
    half: Vec2,
}

impl Surroundings<'_> {
    /// (cost, free) of the label centred at `centre`: free is no overlap, no line across,
    /// inside, unambiguous.
    fn judge(&self, centre: Vec2) -> (f32, bool) {
        let rect = ScreenRect::around(centre, self.half);
        let mut cost = 0.0;
        let mut free = true;
        if rect.min.x < self.border.min.x
            || rect.min.y < self.border.min.y
            || rect.max.x > self.border.max.x
            || rect.max.y > self.border.max.y
        {
            cost += HARD;
            free = false;
        }
        for other in self.placed {
            let area = rect.overlap_area(&other.inflate(LABEL_PAD));
            if area > 0.0 {
                cost += HARD + area;
                free = false;
            }
        }
        for s in &self.near {
            let crossed = rect
                .inflate(s.half_width + LINE_PAD)
                .clipped_length(s.a, s.b);
            if crossed > 0.0 {
                cost += 2.0 * crossed;
                free = false;
            }
        }
        for (a, b) in self.leader_segments {
            let crossed = rect.inflate(LINE_PAD).clipped_length(*a, *b);
            if crossed > 0.0 {
                cost += 2.0 * crossed;
                free = false;
            }
        }
        // A label far enough to need a leader needs one that crosses no other label.
        let (from, to) = leader_ends(self.anchor, centre, self.half);
        if rect.distance(self.anchor) > LEADER_BEYOND {
            for other in self.placed {
                let crossed = other.inflate(LABEL_PAD).clipped_length(from, to);
                if crossed > 0.0 {
                    cost += 4.0 * crossed;
                    free = false;
                }
            }
        }
        for hull in self.silhouettes {
            let probes = [
                centre,
                rect.min,
                rect.max,
                Vec2::new(rect.min.x, rect.max.y),
                Vec2::new(rect.max.x, rect.min.y),
            ];
            cost += 5.0 * probes.iter().filter(|p| inside(hull, **p)).count() as f32;
        }
        for other in &self.others {
            if rect.inflate(4.0).contains(*other) {
                cost += 40.0;
                free = false;
            } else if rect.distance(*other) + AMBIGUITY_MARGIN < rect.distance(self.anchor) {
                // It would read as the other self.anchor's label.
                cost += 12.0;
                free = false;
            }
        }
        (cost, free)
    }

    /// How far the box centred at `centre` would be from its anchor.
    fn clearance_at(&self, centre: Vec2) -> f32 {
        ScreenRect::around(centre, self.half).distance(self.anchor)
    }

    /// Whether the label may stand at `centre`: clear of its anchor and free.
    fn fits(&self, centre: Vec2) -> bool {
        self.clearance_at(centre) >= 2.0 && self.judge(centre).1
    }

    /// The label's centre and its clearance. The frame before's spot (`remembered`, a
    /// displacement from `preferred`) while it stays free, the preferred one when that is
    /// free and near; else the free spot nearest to where the figure asked, searched outwards
    /// on fine rings (as the figure moves, that spot moves with it, so a label stays where it
    /// was unless it must move); else the cheapest candidate round the anchor.
    fn choose(
        &self,
        preferred: Vec2,
        base: Vec2,
        asked: Vec2,
        remembered: Option<Vec2>,
    ) -> (Vec2, f32) {
        let at = |centre: Vec2| (centre, self.clearance_at(centre));
        if let Some(d) = remembered {
            if d.length() < SETTLE && self.fits(preferred) {
                return at(preferred);
            }
            if self.fits(preferred + d) {
                return at(preferred + d);
            }
        }
        for r in 0..=SEARCH_RINGS {
            let radius = r as f32 * SEARCH_STEP;
            let count = if r == 0 {
                1
            } else {
                ((std::f32::consts::TAU * radius / SEARCH_STEP) as usize).max(8)
            };
            for k in 0..count {
                let centre = preferred + around(base, k, count) * radius;
                if self.fits(centre) {
                    return at(centre);
                }
            }
        }
        // Nowhere free near: the cheapest of the candidates round the anchor.
        let mut best: Option<(f32, Vec2)> = None;
        for (ring, gap) in RINGS.iter().enumerate() {
            for k in 0..DIRECTIONS {
                let u = around(base, k, DIRECTIONS);
                let exit = exit_along(u, self.half);
                let reach = asked.length().max(exit) + gap;
                let centre = self.anchor + u * reach;
                let (cost, _) = self.judge(centre);
                let cost = cost + 0.25 * (centre - preferred).length() + 2.0 * ring as f32;
                if best.is_none_or(|(c, _)| cost < c) {
                    best = Some((cost, centre));
                }
            }
        }
        let (_, centre) = best.expect("candidates were tried");
        at(centre)
    }
}

/// The k-th of `count` directions round `base`: `base` first, then alternately either side
/// (0, +1, −1, +2, −2, … steps of a turn / count), so nearer the preferred side comes first.
fn around(base: Vec2, k: usize, count: usize) -> Vec2 {
    let step = (k as i32 + 1) / 2 * if k % 2 == 1 { 1 } else { -1 };
    Vec2::from_angle(step as f32 * std::f32::consts::TAU / count as f32).rotate(base)
}

/// How far from a box's centre (half extents `half`) its edge lies along the unit `u`.
fn exit_along(u: Vec2, half: Vec2) -> f32 {
    (half.x / u.x.abs().max(1e-6)).min(half.y / u.y.abs().max(1e-6))
}

/// A leader line's ends: just off the anchor, and just short of the label's box.
fn leader_ends(anchor: Vec2, centre: Vec2, half: Vec2) -> (Vec2, Vec2) {
    let toward = (anchor - centre).normalize_or_zero();
    let exit = exit_along(toward, half);
    (anchor - toward * 2.0, centre + toward * (exit + 3.0))
}

/// Pixels of gap (at 720p) on each side of a line that passes in front, beyond its half width.
const GAP: f32 = 2.5;
/// Crossings this close (pixels) to either line's end are joints, not crossings.
const JOINT: f32 = 7.0;

/// Where two straight, solid lines cross on the screen, the one behind gets a small gap (the
/// textbook's way of showing which passes in front). Lines of two points without a dash take
/// part: axes, vectors, the box's edges.
pub(crate) fn gap_crossings(frame: &mut Frame, aspect: f32) {
    let screen = Screen::new(frame, aspect);
    let forward = (frame.camera.target - frame.camera.eye).normalize();
    let eye = frame.camera.eye;
    struct Straight {
        index: usize,
        a: Vec2,
        b: Vec2,
        from: Vec3,
        to: Vec3,
        half_width: f32,
    }
    let straight: Vec<Straight> = frame
        .lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.points.len() == 2 && l.dash.is_none() && l.color.0[3] > 0.0)
        .filter_map(|(index, l)| {
            let (a, b) = (screen.project(l.points[0])?, screen.project(l.points[1])?);
            ((b - a).length() > 2.0 * JOINT).then_some(Straight {
                index,
                a,
                b,
                from: l.points[0],
                to: l.points[1],
                half_width: 0.5 * l.width,
            })
        })
        .collect();
    // Gaps, as parameter intervals along each line.
    let mut gaps: HashMap<usize, Vec<(f32, f32)>> = HashMap::new();
    for (n, p) in straight.iter().enumerate() {
        for q in &straight[n + 1..] {
            let (dp, dq) = (p.b - p.a, q.b - q.a);
            let denom = dp.perp_dot(dq);
            if denom.abs() < 1e-6 {
                continue;
            }
            let s = (q.a - p.a).perp_dot(dq) / denom;
            let u = (q.a - p.a).perp_dot(dp) / denom;
            if !(0.0..=1.0).contains(&s) || !(0.0..=1.0).contains(&u) {
                continue;
            }
            let at = p.a + dp * s;
            if [p.a, p.b, q.a, q.b]
                .iter()
                .any(|e| (*e - at).length() < JOINT)
            {
                continue;
            }
            let depth = |from: Vec3, to: Vec3, t: f32| (from + (to - from) * t - eye).dot(forward);
            let (dp_depth, dq_depth) = (depth(p.from, p.to, s), depth(q.from, q.to, u));
            // Lines that meet in space (a box's edges at a corner) have no front and back.
            if (dp_depth - dq_depth).abs() < 1e-4 * dp_depth.abs().max(1.0) {
                continue;
            }
            let (behind, t, front) = if dp_depth > dq_depth {
                (p, s, q)
            } else {
                (q, u, p)
            };
            let half = (front.half_width + GAP) / (behind.b - behind.a).length();
            gaps.entry(behind.index)
                .or_default()
                .push(((t - half).max(0.0), (t + half).min(1.0)));
        }
    }
    if gaps.is_empty() {
        return;
    }
    let mut lines = Vec::with_capacity(frame.lines.len() + 2 * gaps.len());
    for (index, line) in std::mem::take(&mut frame.lines).into_iter().enumerate() {
        let Some(mut cuts) = gaps.remove(&index) else {
            lines.push(line);
            continue;
        };
        cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (from, to) = (line.points[0], line.points[1]);
        let mut start = 0.0f32;
        let mut pieces = Vec::new();
        for (g0, g1) in cuts {
            if g0 > start {
                pieces.push((start, g0));
            }
            start = start.max(g1);
        }
        if start < 1.0 {
            pieces.push((start, 1.0));
        }
        for (t0, t1) in pieces {
            lines.push(Line {
                points: vec![from + (to - from) * t0, from + (to - from) * t1],
                // The arrowhead stays on the piece that ends at the tip.
                arrow: if t1 >= 1.0 { line.arrow } else { None },
                ..line.clone()
            });
        }
    }
    frame.lines = lines;
}

/// The world point at `pixel` (720p) at the depth of `at`.
fn unproject(frame: &Frame, screen: &Screen, at: Vec3, pixel: Vec2) -> Option<Vec3> {
    let c = screen.view_proj * Vec4::new(at.x, at.y, at.z, 1.0);
    if c.w <= 1e-6 {
        return None;
    }
    let ndc = Vec2::new(
        pixel.x / screen.size.x * 2.0 - 1.0,
        1.0 - pixel.y / screen.size.y * 2.0,
    );
    let clip = Vec4::new(ndc.x * c.w, ndc.y * c.w, c.z, c.w);
    let world = screen.view_proj.inverse() * clip;
    let _ = frame;
    (world.w.abs() > 1e-9).then(|| world.truncate() / world.w)
}

/// The convex hull of points, counter-clockwise (monotone chain).
pub fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    if points.len() > 64 {
        points = without_inner_points(points);
    }
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The points less those well inside the octagon of the extreme ones (least and most x, y,
/// x + y, x − y: Akl and Toussaint's filter), which cannot be corners of the hull: a dense
/// mesh's hundreds of thousands of corners then sort in a few thousand. A point within a
/// rounding margin of the octagon's edge is kept.
fn without_inner_points(points: Vec<Vec2>) -> Vec<Vec2> {
    let keys: [fn(Vec2) -> f32; 4] = [|p| p.x, |p| p.y, |p| p.x + p.y, |p| p.x - p.y];
    let mut extremes = Vec::with_capacity(8);
    for key in keys {
        let finite = points.iter().copied().filter(|p| p.is_finite());
        let least = finite.clone().min_by(|a, b| key(*a).total_cmp(&key(*b)));
        let most = finite.max_by(|a, b| key(*a).total_cmp(&key(*b)));
        extremes.extend(least.into_iter().chain(most));
    }
    let octagon = convex_hull(extremes);
    if octagon.len() < 3 {
        return points;
    }
    let (lo, hi) = octagon
        .iter()
        .fold((octagon[0], octagon[0]), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    let margin = 1e-4 * (hi - lo).length_squared();
    let well_inside = |p: Vec2| {
        (0..octagon.len()).all(|i| {
            let (a, b) = (octagon[i], octagon[(i + 1) % octagon.len()]);
            (b - a).perp_dot(p - a) > margin
        })
    };
    points.into_iter().filter(|p| !well_inside(*p)).collect()
}

fn inside(hull: &[Vec2], p: Vec2) -> bool {
    hull.len() >= 3
        && (0..hull.len())
            .all(|k| (hull[(k + 1) % hull.len()] - hull[k]).perp_dot(p - hull[k]) >= 0.0)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_hull_of_many_points_is_the_hull_without_the_filter() {
        // The filter drops points well inside; the hull must not change by a corner.
        let mut seed = 5u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f32 / (1u64 << 53) as f32
        };
        for round in 0..40 {
            let n = 65 + 97 * round;
            let points: Vec<Vec2> = (0..n)
                .map(|k| {
                    // Discs, thin slivers and squares, with repeated points.
                    let (a, r) = (next() * std::f32::consts::TAU, next().sqrt());
                    let p = match round % 3 {
                        0 => Vec2::new(a.cos(), a.sin()) * r * 300.0,
                        1 => Vec2::new(next() * 900.0, next() * 4.0 + 0.5 * k as f32),
                        _ => Vec2::new((next() * 8.0).round(), (next() * 8.0).round()) * 50.0,
                    };
                    p + Vec2::new(640.0, 360.0)
                })
                .collect();
            let mut plain = points.clone();
            plain.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
            plain.truncate(64.min(plain.len()));
            let filtered = without_inner_points(points.clone());
            assert!(
                filtered.len() < points.len() || round % 3 == 1,
                "round {round}"
            );
            // The hull of the whole set by the small-set path (64 points at a time, merged).
            let mut whole: Vec<Vec2> = Vec::new();
            for chunk in points.chunks(60) {
                whole.extend(convex_hull(chunk.to_vec()));
                whole = convex_hull(whole);
            }
            assert_eq!(convex_hull(points), whole, "round {round}");
        }
    }

    use super::*;

    #[test]
    fn a_segment_through_a_box_is_clipped_to_its_width() {
        let r = ScreenRect::around(Vec2::ZERO, Vec2::new(10.0, 5.0));
        let across = r.clipped_length(Vec2::new(-30.0, 0.0), Vec2::new(30.0, 0.0));
        assert!((across - 20.0).abs() < 1e-4);
        assert_eq!(
            r.clipped_length(Vec2::new(-30.0, 6.0), Vec2::new(30.0, 6.0)),
            0.0
        );
        let ending_inside = r.clipped_length(Vec2::new(-30.0, 0.0), Vec2::new(0.0, 0.0));
        assert!((ending_inside - 10.0).abs() < 1e-4);
    }

    #[test]
    fn wider_text_has_a_wider_box() {
        let label = |text: &str| Label {
            anchor: Vec3::ZERO,
            text: text.into(),
            color: Color::WHITE,
            size: 20.0,
            offset: [0.0, 0.0],
            preferred_offset: [0.0, 0.0],
            priority: 0,
        };
        let extent = |text: &str, face| label_extent(&label(text), face);
        let (x, chi) = (
            extent("x", Typeface::Sans),
            extent("χ = 137.8°", Typeface::Sans),
        );
        assert!(x.x > 8.0 && x.x < 16.0, "{x}");
        assert!(chi.x > 7.0 * x.x, "{chi}");
        // The serif face has its own advances.
        assert_ne!(
            extent("θ = 40°", Typeface::Serif),
            extent("θ = 40°", Typeface::Sans)
        );
    }

    /// Two lines crossing in an orthographic view from +z: x at height 1, y at height 0.
    fn crossing(x_depth: f32, y_depth: f32) -> Frame {
        use super::super::frame::{Camera, Projection};
        let line = |a: Vec3, b: Vec3| Line {
            points: vec![a, b],
            color: Color([0.0, 0.0, 0.0, 1.0]),
            width: 2.0,
            dash: None,
            hidden: Hidden::Shown,
            arrow: Some((12.0, 4.5)),
        };
        Frame {
            background: Color::WHITE,
            camera: Camera {
                eye: Vec3::new(0.0, 0.0, 10.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                projection: Projection::Orthographic { height: 4.0 },
                window: Camera::WHOLE,
            },
            light: Vec3::Z,
            meshes: vec![],
            lines: vec![
                line(Vec3::new(-1.0, 0.0, x_depth), Vec3::new(1.0, 0.0, x_depth)),
                line(Vec3::new(0.0, -1.0, y_depth), Vec3::new(0.0, 1.0, y_depth)),
                // Meets the first at its end: a joint, no gap.
                line(Vec3::new(1.0, 0.0, x_depth), Vec3::new(1.0, 1.0, 0.5)),
            ],
            casings: Vec::new(),
            labels: vec![],
            captions: vec![],
            overlay: vec![],
            label_halo: None,
            typeface: Default::default(),
        }
    }

    #[test]
    fn the_line_behind_a_crossing_gets_a_gap_and_keeps_its_arrow() {
        let mut frame = crossing(1.0, 0.0);
        gap_crossings(&mut frame, 1.0);
        // y (farther from the eye at +z) is cut in two around x = 0; x and the joint stay whole.
        assert_eq!(frame.lines.len(), 4);
        let x = &frame.lines[0];
        assert_eq!(
            x.points,
            vec![Vec3::new(-1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0)]
        );
        let (low, high) = (&frame.lines[1], &frame.lines[2]);
        // 360 px per 2 units: the gap is (1 + 2.5) px each side = 0.0194 units.
        let gap = 3.5 * 4.0 / 720.0;
        assert!((low.points[1].y + gap).abs() < 1e-4, "{:?}", low.points);
        assert!((high.points[0].y - gap).abs() < 1e-4, "{:?}", high.points);
        assert!(
            low.arrow.is_none() && high.arrow.is_some(),
            "the head stays at the tip"
        );
        // The other way round, x is cut instead.
        let mut frame = crossing(0.0, 1.0);
        gap_crossings(&mut frame, 1.0);
        assert_eq!(frame.lines[1].points.len(), 2);
        assert!(frame.lines[0].points[1].x < 0.0 && frame.lines[1].points[0].x > 0.0);
    }

    #[test]
    fn the_hull_of_a_square_holds_its_centre_only() {
        let hull = convex_hull(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(0.5, 0.5),
        ]);
        assert_eq!(hull.len(), 4);
        assert!(inside(&hull, Vec2::new(0.5, 0.5)));
        assert!(!inside(&hull, Vec2::new(1.5, 0.5)));
    }
}
