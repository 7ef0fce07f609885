//! The stride example: one stride through every map, in the x–y plane.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axes::{linear_chart, MARGIN, X_LABEL_AREA, Y_LABEL_AREA};
use super::style::{
    anchored, fpx, legend, marker, px, stroke, upx, Palette, Swatch, LINE, MARKER, THIN, TICK_TEXT,
    TRUTH,
};
use super::{Drawn, Root};
use crate::experiments::example::{Curve, StrideExample};

/// One stride to draw: the flight from its apex to touchdown, the leg at touchdown, and the
/// curve of each map from there (the first drawn as the reference, black and thickest).
pub(super) struct StridePaths<'a> {
    pub(super) toe_x: f64,
    pub(super) approach: &'a [(f64, f64)],
    pub(super) touchdown: (f64, f64),
    pub(super) truth: &'a Curve,
    pub(super) methods: &'a [Curve],
}

impl<'a> From<&'a StrideExample> for StridePaths<'a> {
    fn from(e: &'a StrideExample) -> Self {
        StridePaths {
            toe_x: e.stride.toe_x,
            approach: &e.stride.approach,
            touchdown: e.stride.touchdown,
            truth: &e.stride.truth,
            methods: &e.stride.methods,
        }
    }
}

impl StridePaths<'_> {
    /// The reference's curve, then each method's.
    fn curves(&self) -> impl Iterator<Item = &Curve> {
        std::iter::once(self.truth).chain(self.methods)
    }
}

/// The stride example: the truth and every method from one touchdown, with an inset when the
/// predicted apexes are too close to tell apart.
pub(super) fn draw_stride<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    e: &StrideExample,
    palette: &Palette,
) -> Drawn<DB> {
    let mut entries = vec![(Swatch::Line(TRUTH, false), "exact (truth)".to_string())];
    entries.extend(
        e.stride
            .methods
            .iter()
            .map(|c| (Swatch::Line(palette.look(&c.key), true), c.key.clone())),
    );
    draw_strides(
        root,
        area,
        &[e.into()],
        &entries,
        e.stride.leg_length,
        palette,
        true,
    )
}

/// `strides` in the x–y plane at equal scales, over the ground, with `entries` as the legend
/// (and, with `inset`, the first stride's next apexes magnified when they are close).
pub(super) fn draw_strides<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    strides: &[StridePaths],
    entries: &[(Swatch, String)],
    leg_length: f64,
    palette: &Palette,
    inset: bool,
) -> Drawn<DB> {
    let area = legend(area, entries)?;
    // Every point drawn, the legs sampled along their length: for the ranges and for placing
    // the inset where it covers nothing.
    let mut points: Vec<(f64, f64)> = Vec::new();
    for s in strides {
        let toe = s.toe_x;
        let leg = |(x, y): (f64, f64)| {
            (0..=20).map(move |i| {
                let f = i as f64 / 20.0;
                (toe + f * (x - toe), f * y)
            })
        };
        points.extend(s.approach.iter().copied().chain(leg(s.touchdown)));
        for c in s.curves() {
            points.extend(c.stance.iter().chain(&c.flight).chain(&c.next_apex));
            points.extend(c.liftoff.into_iter().flat_map(leg));
        }
    }
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for &(x, y) in points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
    {
        (x0, x1, y1) = (x0.min(x), x1.max(x), y1.max(y));
    }
    if x0 > x1 {
        (x0, x1, y1) = (0.0, leg_length, leg_length);
    }
    // Equal scales: stretch whichever range is short of the plotting area's aspect ratio.
    let (w, h) = area.dim_in_pixel();
    // (A legend of very many methods may leave no room; the figure is then merely empty.)
    let pw = w.saturating_sub(upx(3 * MARGIN + Y_LABEL_AREA)).max(1) as f64;
    let ph = h.saturating_sub(upx(2 * MARGIN + X_LABEL_AREA)).max(1) as f64;
    let pad = 0.05 * (x1 - x0).max(y1).max(leg_length);
    let (mut x0, mut x1, y0, mut y1) = (x0 - pad, x1 + pad, -0.6 * pad, y1 + pad);
    let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
    let grow = (scale * pw - (x1 - x0)) / 2.0;
    (x0, x1, y1) = (x0 - grow, x1 + grow, y0 + scale * ph);
    let chart = linear_chart(&area, (x0..x1, y0..y1), ("x (m)", "y (m)"))?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let main = View {
        window: (x0, y0, x1, y1),
        pixels: (xs.start, ys.start, xs.end, ys.end),
    };
    // The ground, hatched below.
    let ((gx0, gy), (gx1, _)) = (main.pixel((x0, 0.0)), main.pixel((x1, 0.0)));
    root.draw(&PathElement::new(
        vec![(gx0, gy), (gx1, gy)],
        stroke(BLACK, THIN),
    ))?;
    let depth = (ys.end - gy).min(px(12));
    for x in (gx0..gx1 - depth).step_by(px(14) as usize) {
        root.draw(&PathElement::new(
            vec![(x + depth, gy), (x, gy + depth)],
            stroke(RGBColor(120, 120, 120), 1),
        ))?;
    }
    for s in strides {
        draw_paths(root, &main, s, palette)?;
    }
    match strides.first().filter(|_| inset) {
        Some(s) => match zoom(s, leg_length, &main, &points) {
            Some(zoom) => draw_zoom(root, &main, &zoom, s, palette),
            None => Ok(()),
        },
        None => Ok(()),
    }
}

/// A window `(x0, y0, x1, y1)` of the x–y plane (m) shown at equal scales in the pixel
/// rectangle `(left, top, right, bottom)`.
pub(super) struct View {
    window: (f64, f64, f64, f64),
    pixels: (i32, i32, i32, i32),
}

impl View {
    fn exact(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (x0, y0, x1, y1) = self.window;
        let (l, t, r, b) = self.pixels;
        (
            l as f64 + (x - x0) / (x1 - x0) * (r - l) as f64,
            b as f64 - (y - y0) / (y1 - y0) * (b - t) as f64,
        )
    }

    fn pixel(&self, p: (f64, f64)) -> (i32, i32) {
        let (x, y) = self.exact(p);
        (x.round() as i32, y.round() as i32)
    }

    fn contains(&self, p: (f64, f64)) -> bool {
        let (x0, y0, x1, y1) = self.window;
        (x0..=x1).contains(&p.0) && (y0..=y1).contains(&p.1)
    }

    /// `path` cut to the window (Liang–Barsky on each segment), as pixel polylines.
    fn clip(&self, path: &[(f64, f64)]) -> Vec<Vec<(i32, i32)>> {
        let (l, t, r, b) = self.pixels;
        let (l, t, r, b) = (l as f64, t as f64, r as f64, b as f64);
        let mut runs: Vec<Vec<(i32, i32)>> = Vec::new();
        let mut open = false;
        for pair in path.windows(2) {
            let (p, q) = (self.exact(pair[0]), self.exact(pair[1]));
            let (dx, dy) = (q.0 - p.0, q.1 - p.1);
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            let visible = [(-dx, p.0 - l), (dx, r - p.0), (-dy, p.1 - t), (dy, b - p.1)]
                .into_iter()
                .all(|(den, num)| {
                    if den == 0.0 {
                        return num >= 0.0;
                    }
                    let at = num / den;
                    if den < 0.0 {
                        t0 = t0.max(at);
                    } else {
                        t1 = t1.min(at);
                    }
                    t0 <= t1
                });
            if !visible {
                open = false;
                continue;
            }
            let at = |s: f64| ((p.0 + s * dx).round() as i32, (p.1 + s * dy).round() as i32);
            if !open || t0 > 0.0 {
                runs.push(vec![at(t0)]);
            }
            runs.last_mut().expect("just pushed").push(at(t1));
            open = t1 >= 1.0;
        }
        runs
    }

    fn line<DB: DrawingBackend>(
        &self,
        root: &Root<DB>,
        path: &[(f64, f64)],
        style: ShapeStyle,
        dashed: bool,
    ) -> Drawn<DB> {
        for run in self.clip(path) {
            if dashed {
                root.draw(&DashedPathElement::new(run, upx(10), upx(7), style))?;
            } else {
                root.draw(&PathElement::new(run, style))?;
            }
        }
        Ok(())
    }
}

/// The stride of every map in `view`: the approach, the legs, the stances, the flights and
/// the apexes (a marker only when its centre is in the window).
pub(super) fn draw_paths<DB: DrawingBackend>(
    root: &Root<DB>,
    view: &View,
    e: &StridePaths,
    palette: &Palette,
) -> Drawn<DB> {
    let toe = (e.toe_x, 0.0);
    view.line(root, e.approach, stroke(BLACK, THIN), false)?;
    view.line(
        root,
        &[toe, e.touchdown],
        stroke(RGBColor(140, 140, 140), LINE),
        false,
    )?;
    // The truth first and thickest, so that every prediction stays visible on top of it.
    for c in e.curves() {
        let (look, width) = if std::ptr::eq(c, e.truth) {
            (TRUTH, LINE + 2)
        } else {
            (palette.look(&c.key), LINE)
        };
        view.line(root, &c.stance, stroke(look.color, width), false)?;
        if let Some(lo) = c.liftoff {
            view.line(root, &[toe, lo], stroke(look.color, THIN), false)?;
        }
        view.line(root, &c.flight, stroke(look.color, width), true)?;
    }
    let apex = e.approach.first().copied();
    for (p, look, filled) in [(apex, TRUTH, false), (Some(toe), TRUTH, true)] {
        if let Some(p) = p.filter(|p| view.contains(*p)) {
            marker(root, view.pixel(p), look, filled)?;
        }
    }
    for c in e.methods {
        if let Some(p) = c.next_apex.filter(|p| view.contains(*p)) {
            marker(root, view.pixel(p), palette.look(&c.key), true)?;
        }
    }
    // The true apex as a ring around the predictions, which may sit right on it.
    if let Some(p) = e.truth.next_apex.filter(|p| view.contains(*p)) {
        root.draw(&Circle::new(
            view.pixel(p),
            px(MARKER + 5),
            stroke(BLACK, THIN),
        ))?;
    }
    Ok(())
}

/// Inset size (px).
pub(super) const INSET: (i32, i32) = (300, 210);
/// Predictions farther than this (px) from the true apex are told apart without an inset.
pub(super) const INSET_WHEN_CLOSER: f64 = 60.0;

/// A magnified view of the true next apex and the predictions too close to it to tell apart
/// in `main` (`None` when there are none), placed in the corner above the ground that covers
/// the fewest points of the stride and not the region it magnifies.
pub(super) fn zoom(
    e: &StridePaths,
    leg_length: f64,
    main: &View,
    points: &[(f64, f64)],
) -> Option<View> {
    let truth = e.truth.next_apex?;
    let t = main.exact(truth);
    let predicted: Vec<(f64, f64)> = e
        .methods
        .iter()
        .filter_map(|c| c.next_apex)
        .filter(|&p| {
            let q = main.exact(p);
            (q.0 - t.0).hypot(q.1 - t.1) < fpx(INSET_WHEN_CLOSER)
        })
        .collect();
    if predicted.is_empty() {
        return None;
    }
    let (mut x0, mut y0, mut x1, mut y1) = (truth.0, truth.1, truth.0, truth.1);
    for &(x, y) in &predicted {
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
    }
    // A margin around the apexes, at least a few centimetres of the leg's scale.
    let least = 0.03 * leg_length;
    let hx = (0.7 * (x1 - x0)).max(least);
    let hy = (0.7 * (y1 - y0)).max(least);
    let inset = (px(INSET.0), px(INSET.1));
    let scale = (2.0 * hx / inset.0 as f64).max(2.0 * hy / inset.1 as f64);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (scale * inset.0 as f64 / 2.0, scale * inset.1 as f64 / 2.0);
    let window = (cx - hx, cy - hy, cx + hx, cy + hy);
    // Above the ground, which stays in sight.
    let (l, t, r, b) = main.pixels;
    let b = b.min(main.pixel((0.0, 0.0)).1);
    let (w, h, gap) = (inset.0, inset.1, px(14));
    let marked = {
        let (a, b) = (
            main.pixel((window.0, window.1)),
            main.pixel((window.2, window.3)),
        );
        (a.0, b.1, b.0, a.1)
    };
    let overlaps = |p: (i32, i32, i32, i32), q: (i32, i32, i32, i32)| {
        p.0 < q.2 + gap && q.0 < p.2 + gap && p.1 < q.3 + gap && q.1 < p.3 + gap
    };
    let pixels = [
        (r - gap - w, b - gap - h),
        (l + gap, b - gap - h),
        (l + gap, t + gap),
        (r - gap - w, t + gap),
    ]
    .into_iter()
    .map(|(x, y)| (x, y, x + w, y + h))
    .filter(|rect| !overlaps(*rect, marked))
    .min_by_key(|rect| {
        points
            .iter()
            .filter(|&&p| {
                let (x, y) = main.pixel(p);
                x >= rect.0 && x <= rect.2 && y >= rect.1 && y <= rect.3
            })
            .count()
    })?;
    Some(View { window, pixels })
}

/// The inset: the region it magnifies marked in `main`, the magnified stride and a scale bar.
pub(super) fn draw_zoom<DB: DrawingBackend>(
    root: &Root<DB>,
    main: &View,
    zoom: &View,
    e: &StridePaths,
    palette: &Palette,
) -> Drawn<DB> {
    let (x0, y0, x1, y1) = zoom.window;
    let frame = stroke(RGBColor(90, 90, 90), 1);
    root.draw(&Rectangle::new(
        [main.pixel((x0, y1)), main.pixel((x1, y0))],
        frame,
    ))?;
    let (l, t, r, b) = zoom.pixels;
    root.draw(&Rectangle::new([(l, t), (r, b)], WHITE.filled()))?;
    draw_paths(root, zoom, e, palette)?;
    root.draw(&Rectangle::new([(l, t), (r, b)], frame))?;
    root.draw(&Text::new(
        "next apex",
        (l + px(10), t + px(8)),
        anchored(TICK_TEXT, HPos::Left, VPos::Top),
    ))?;
    // The longest 1, 2 or 5 × 10ⁿ m that fits in a third of the inset.
    let most = (x1 - x0) / 3.0;
    let decade = 10f64.powf(most.log10().floor());
    let length = [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|v| *v <= most)
        .unwrap_or(decade);
    let bar = (length / (x1 - x0) * (r - l) as f64).round() as i32;
    let (bx, by) = (l + px(14), b - px(14));
    let style = stroke(BLACK, THIN);
    root.draw(&PathElement::new(vec![(bx, by), (bx + bar, by)], style))?;
    for x in [bx, bx + bar] {
        root.draw(&PathElement::new(
            vec![(x, by - px(5)), (x, by + px(5))],
            style,
        ))?;
    }
    let label = if length >= 1.0 {
        format!("{} m", length)
    } else if length >= 0.01 {
        format!("{} cm", (length * 100.0).round())
    } else {
        format!("{} mm", (length * 1e4).round() / 10.0)
    };
    root.draw(&Text::new(
        label,
        (bx + bar + px(8), by),
        anchored(TICK_TEXT, HPos::Left, VPos::Center),
    ))
}
