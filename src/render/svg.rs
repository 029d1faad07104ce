//! A small SVG builder in world coordinates (y up), with a scale bar.

use crate::geometry::{Point, Polygon};
use std::fmt::Write;

/// Stroke and fill of a drawn item.
#[derive(Clone, Debug)]
pub struct Style {
    /// Stroke colour (any SVG colour), or `none`.
    pub stroke: String,
    /// Fill colour, or `none`.
    pub fill: String,
    /// Fill opacity in [0, 1].
    pub fill_opacity: f64,
    /// Stroke width in pixels.
    pub width: f64,
    /// Dash pattern in pixels (empty for solid).
    pub dash: String,
}

impl Style {
    /// A solid outline.
    pub fn stroke(colour: &str, width: f64) -> Style {
        Style {
            stroke: colour.into(),
            fill: "none".into(),
            fill_opacity: 1.0,
            width,
            dash: String::new(),
        }
    }
    /// A filled shape with an outline.
    pub fn filled(fill: &str, opacity: f64, stroke: &str) -> Style {
        Style {
            stroke: stroke.into(),
            fill: fill.into(),
            fill_opacity: opacity,
            width: 1.0,
            dash: String::new(),
        }
    }
    /// The same style, dashed.
    pub fn dashed(mut self) -> Style {
        self.dash = "4 3".into();
        self
    }
    fn attrs(&self) -> String {
        let mut s = format!(
            r#"stroke="{}" stroke-width="{}" fill="{}" fill-opacity="{}""#,
            self.stroke, self.width, self.fill, self.fill_opacity
        );
        if !self.dash.is_empty() {
            let _ = write!(s, r#" stroke-dasharray="{}""#, self.dash);
        }
        s
    }
}

/// An SVG document over a world-coordinate view box. Items are drawn in the order added.
#[derive(Clone, Debug)]
pub struct Svg {
    lo: Point,
    hi: Point,
    px_per_unit: f64,
    body: String,
    title: String,
}

impl Svg {
    /// A picture of the world rectangle `lo..hi` (padded by 5%), about `width_px` wide.
    pub fn new(lo: Point, hi: Point, width_px: f64) -> Svg {
        let pad = 0.05 * (hi.x - lo.x).max(hi.y - lo.y).max(1e-9);
        let lo = Point::new(lo.x - pad, lo.y - pad);
        let hi = Point::new(hi.x + pad, hi.y + pad);
        Svg {
            lo,
            hi,
            px_per_unit: width_px / (hi.x - lo.x),
            body: String::new(),
            title: String::new(),
        }
    }

    /// A picture that fits all the given points.
    pub fn fitting<'a>(points: impl IntoIterator<Item = &'a Point>, width_px: f64) -> Svg {
        let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in points {
            lo.x = lo.x.min(p.x);
            lo.y = lo.y.min(p.y);
            hi.x = hi.x.max(p.x);
            hi.y = hi.y.max(p.y);
        }
        if !lo.x.is_finite() {
            lo = Point::new(0.0, 0.0);
            hi = Point::new(1.0, 1.0);
        }
        Svg::new(lo, hi, width_px)
    }

    /// Sets a caption drawn at the top left.
    pub fn title(&mut self, t: &str) -> &mut Self {
        self.title = t.into();
        self
    }

    fn px(&self, p: &Point) -> (f64, f64) {
        (
            (p.x - self.lo.x) * self.px_per_unit,
            (self.hi.y - p.y) * self.px_per_unit,
        )
    }

    /// Length in pixels of `d` world units.
    pub fn scale(&self) -> f64 {
        self.px_per_unit
    }

    /// A closed polygon through `pts`.
    pub fn polygon_points(&mut self, pts: &[Point], style: &Style) -> &mut Self {
        let coords: Vec<String> = pts
            .iter()
            .map(|p| {
                let (x, y) = self.px(p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            self.body,
            r#"<polygon points="{}" {}/>"#,
            coords.join(" "),
            style.attrs()
        );
        self
    }

    /// A polygon.
    pub fn polygon(&mut self, poly: &Polygon, style: &Style) -> &mut Self {
        self.polygon_points(poly.vertices(), style)
    }

    /// An open polyline.
    pub fn polyline(&mut self, pts: &[Point], style: &Style) -> &mut Self {
        let coords: Vec<String> = pts
            .iter()
            .map(|p| {
                let (x, y) = self.px(p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let mut st = style.clone();
        st.fill = "none".into();
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" {}/>"#,
            coords.join(" "),
            st.attrs()
        );
        self
    }

    /// A segment.
    pub fn line(&mut self, a: &Point, b: &Point, style: &Style) -> &mut Self {
        self.polyline(&[*a, *b], style)
    }

    /// A circle of world radius `r`.
    pub fn circle(&mut self, c: &Point, r: f64, style: &Style) -> &mut Self {
        let (x, y) = self.px(c);
        let _ = writeln!(
            self.body,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" {}/>"#,
            (r * self.px_per_unit).max(0.5),
            style.attrs()
        );
        self
    }

    /// A dot of `radius_px` pixels.
    pub fn dot(&mut self, c: &Point, radius_px: f64, colour: &str) -> &mut Self {
        let (x, y) = self.px(c);
        let _ = writeln!(
            self.body,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{radius_px}" fill="{colour}" stroke="none"/>"#
        );
        self
    }

    /// A text label at a world point.
    pub fn text(&mut self, at: &Point, s: &str, size_px: f64, colour: &str) -> &mut Self {
        let (x, y) = self.px(at);
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" font-family="sans-serif" font-size="{size_px}" fill="{colour}">{}</text>"#,
            escape(s)
        );
        self
    }

    /// Raw SVG appended to the body (already in pixel coordinates).
    pub fn raw(&mut self, s: &str) -> &mut Self {
        self.body.push_str(s);
        self
    }

    /// The finished document, with a white background, the caption and a scale bar.
    pub fn finish(&self) -> String {
        let w = (self.hi.x - self.lo.x) * self.px_per_unit;
        let h = (self.hi.y - self.lo.y) * self.px_per_unit;
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.2} {h:.2}">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        s.push_str(&self.body);
        // Scale bar: the largest 1-2-5 length under a fifth of the width.
        let target = (self.hi.x - self.lo.x) / 5.0;
        let mag = 10f64.powf(target.log10().floor());
        let len = [5.0, 2.0, 1.0]
            .iter()
            .map(|m| m * mag)
            .find(|l| *l <= target)
            .unwrap_or(mag);
        let (x0, y0) = (10.0, h - 12.0);
        let x1 = x0 + len * self.px_per_unit;
        let _ = writeln!(
            s,
            r#"<line x1="{x0}" y1="{y0}" x2="{x1:.2}" y2="{y0}" stroke="black" stroke-width="2"/><text x="{x0}" y="{:.0}" font-family="sans-serif" font-size="11">{}</text>"#,
            y0 - 4.0,
            fmt_len(len)
        );
        if !self.title.is_empty() {
            let _ = writeln!(
                s,
                r#"<text x="10" y="18" font-family="sans-serif" font-size="14">{}</text>"#,
                escape(&self.title)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

fn fmt_len(l: f64) -> String {
    if l >= 1.0 {
        format!("{l:.0}")
    } else {
        format!("{l}")
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;

    #[test]
    fn draws_well_formed_svg() {
        let mut svg = Svg::new(pt(0.0, 0.0), pt(100.0, 50.0), 400.0);
        svg.title("a <test> & more");
        svg.circle(&pt(10.0, 10.0), 5.0, &Style::stroke("red", 1.0));
        let s = svg.finish();
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert!(s.contains("&lt;test&gt; &amp;"));
        assert_eq!(s.matches("<circle").count(), 1);
    }
}
