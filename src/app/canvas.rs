//! The canvas backend the app draws on: the drawing operations of plotters-canvas 0.3.1's
//! `CanvasBackend` (MIT; the same canvas calls with the same coordinates, so the same pixels),
//! with the context's state kept and each text's measure kept.
//!
//! **State.** plotters-canvas formats a colour string (`rgba(r,g,b,a)`) and sets the fill or
//! stroke style, line width, font, text alignment and baseline before every operation. A
//! slider step draws about 1,450 canvas calls on the chart and the two machine views, most of
//! them setting a style the context already has: V8's profile of a step put 0.6 ms in the
//! colour strings and about 0.5 ms in setting `fillStyle`, `font` and the rest (2–8 µs each:
//! the browser parses every colour and font string it is given). [`Canvas`] sets a style only
//! when it differs from the one it last set on this context during this drawing, and keeps the
//! colour strings, made once, as JavaScript strings. A new [`Canvas`] (one per drawing)
//! assumes nothing about the context, so a resized canvas (which resets its state) or another
//! drawing in between cannot leave a stale style.
//!
//! **Text measure.** plotters measures a text on the web by appending a `<span>` to the page
//! and reading its `offsetHeight` (`plotters::style::font::web`), which makes the browser
//! recompute the style and layout of the whole page for every axis label and every label
//! placed by its size, at every redraw (the route view's CPU profile showed `offsetHeight`
//! among the top entries of a slider step). The same text in the same font measures the same,
//! so [`Canvas`] keeps each measure: the first draw measures as plotters does, later draws read
//! the kept size. The pixels are the same; only the repeated layouts go.

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind, FontStyle,
    FontTransform,
};
use std::cell::RefCell;
use std::collections::HashMap;
use wasm_bindgen::prelude::wasm_bindgen;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

#[wasm_bindgen]
extern "C" {
    /// The same 2D context as web-sys's, for the two setters below.
    #[wasm_bindgen(js_name = CanvasRenderingContext2D)]
    type Context2d;
    /// `fillStyle` set to a kept JavaScript string (web-sys's `&str` setter decodes a new one
    /// from the wasm memory at every call).
    #[wasm_bindgen(method, setter = fillStyle)]
    fn set_fill_value(this: &Context2d, value: &JsValue);
    /// `strokeStyle`, likewise.
    #[wasm_bindgen(method, setter = strokeStyle)]
    fn set_stroke_value(this: &Context2d, value: &JsValue);
}

/// Most text sizes kept (the app's labels are a few hundred; a full cache starts afresh).
const KEPT: usize = 4096;
/// Most colour strings kept (the app draws in a few dozen; a full list starts afresh).
const KEPT_COLOURS: usize = 512;

/// (family, style, size bits, rotation, text) → (width, height) [px].
type Key = (String, u8, u64, u8, String);

/// (red, green, blue, alpha bits).
type Colour = (u8, u8, u8, u64);

/// (style, size bits, family) of the font last set.
type Font = (u8, u64, String);

thread_local! {
    static SIZES: RefCell<HashMap<Key, (u32, u32)>> = RefCell::new(HashMap::new());
    /// A short list (the app draws in a few dozen colours), searched in order.
    static COLOURS: RefCell<Vec<(Colour, JsValue)>> = const { RefCell::new(Vec::new()) };
}

/// A drawing error: the browser's exception, as JSON.
#[derive(Debug)]
pub struct CanvasError(String);

impl std::fmt::Display for CanvasError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Canvas Error: {}", self.0)
    }
}

impl std::error::Error for CanvasError {}

fn error_cast(e: JsValue) -> DrawingErrorKind<CanvasError> {
    DrawingErrorKind::DrawingError(CanvasError(
        js_sys::JSON::stringify(&e)
            .map(String::from)
            .unwrap_or_else(|_| "Unknown".to_string()),
    ))
}

/// The context's state as this drawing last set it (`None`: not set by it yet).
#[derive(Default)]
struct Kept {
    fill: Option<Colour>,
    stroke: Option<Colour>,
    line_width: Option<u32>,
    font: Option<Font>,
    align: Option<&'static str>,
    baseline: Option<&'static str>,
}

/// A canvas to draw on with plotters: plotters-canvas's operations, the context's state and the
/// text measures kept.
pub struct Canvas {
    canvas: HtmlCanvasElement,
    context: CanvasRenderingContext2d,
    kept: Kept,
}

impl Canvas {
    pub fn with_canvas_object(canvas: HtmlCanvasElement) -> Option<Canvas> {
        let context: CanvasRenderingContext2d = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        Some(Canvas {
            canvas,
            context,
            kept: Kept::default(),
        })
    }

    fn set_fill(&mut self, c: BackendColor) {
        if changed(&mut self.kept.fill, colour_key(c)) {
            with_colour(c, |v| self.context.unchecked_ref::<Context2d>().set_fill_value(v));
        }
    }

    /// The stroke style and line width (plotters-canvas's `set_line_style`).
    fn set_line_style(&mut self, style: &impl BackendStyle) {
        let c = style.color();
        if changed(&mut self.kept.stroke, colour_key(c)) {
            with_colour(c, |v| self.context.unchecked_ref::<Context2d>().set_stroke_value(v));
        }
        let w = style.stroke_width();
        if changed(&mut self.kept.line_width, w) {
            self.context.set_line_width(f64::from(w));
        }
    }

    fn set_text_style<S: BackendTextStyle>(&mut self, style: &S) {
        let baseline = match style.anchor().v_pos {
            VPos::Top => "top",
            VPos::Center => "middle",
            VPos::Bottom => "bottom",
        };
        if changed(&mut self.kept.baseline, baseline) {
            self.context.set_text_baseline(baseline);
        }
        let align = match style.anchor().h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "center",
        };
        if changed(&mut self.kept.align, align) {
            self.context.set_text_align(align);
        }
        self.set_fill(style.color());
        let family = style.family();
        let (st, size) = (font_style(style.style()), style.size().to_bits());
        let same = self
            .kept
            .font
            .as_ref()
            .is_some_and(|(s, z, f)| (*s, *z) == (st, size) && f == family.as_str());
        if !same {
            self.context.set_font(&format!(
                "{} {}px {}",
                style.style().as_str(),
                style.size(),
                family.as_str(),
            ));
            self.kept.font = Some((st, size, family.as_str().to_string()));
        }
    }
}

/// Whether `value` differs from the one `kept` (then kept in its place): the context's state
/// is set only when it changes.
fn changed<T: PartialEq>(kept: &mut Option<T>, value: T) -> bool {
    if kept.as_ref() == Some(&value) {
        return false;
    }
    *kept = Some(value);
    true
}

fn colour_key(c: BackendColor) -> Colour {
    (c.rgb.0, c.rgb.1, c.rgb.2, c.alpha.to_bits())
}

/// `f` with the colour's CSS string, made once (plotters-canvas's `make_canvas_color`).
fn with_colour(c: BackendColor, f: impl FnOnce(&JsValue)) {
    let k = colour_key(c);
    COLOURS.with(|m| {
        let mut m = m.borrow_mut();
        if let Some((_, v)) = m.iter().find(|(key, _)| *key == k) {
            f(v);
            return;
        }
        if m.len() >= KEPT_COLOURS {
            m.clear();
        }
        let (r, g, b) = c.rgb;
        let v = JsValue::from(format!("rgba({},{},{},{})", r, g, b, c.alpha));
        f(&v);
        m.push((k, v));
    });
}

/// Move a vertical or horizontal line to the half pixel, so it is not blurred
/// (plotters-canvas's `fine_hor_ver_lines`).
fn fine_hor_ver_lines(from: BackendCoord, end: BackendCoord) -> ((f64, f64), (f64, f64)) {
    let mut from = (f64::from(from.0), f64::from(from.1));
    let mut end = (f64::from(end.0), f64::from(end.1));
    if from.0 == end.0 {
        from.0 -= 0.5;
        end.0 -= 0.5;
    }
    if from.1 == end.1 {
        from.1 -= 0.5;
        end.1 -= 0.5;
    }
    (from, end)
}

fn font_style(s: FontStyle) -> u8 {
    match s {
        FontStyle::Normal => 0,
        FontStyle::Oblique => 1,
        FontStyle::Italic => 2,
        FontStyle::Bold => 3,
    }
}

fn rotation(t: FontTransform) -> u8 {
    match t {
        FontTransform::None => 0,
        FontTransform::Rotate90 => 1,
        FontTransform::Rotate180 => 2,
        FontTransform::Rotate270 => 3,
    }
}

impl DrawingBackend for Canvas {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        (self.canvas.width(), self.canvas.height())
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, style: BackendColor) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.alpha == 0.0 {
            return Ok(());
        }
        self.set_fill(style);
        self.context.fill_rect(f64::from(point.0), f64::from(point.1), 1.0, 1.0);
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (from, to) = fine_hor_ver_lines(from, to);
        self.set_line_style(style);
        self.context.begin_path();
        self.context.move_to(from.0, from.1);
        self.context.line_to(to.0, to.1);
        self.context.stroke();
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (x, y) = (f64::from(upper_left.0), f64::from(upper_left.1));
        let (w, h) = (
            f64::from(bottom_right.0 - upper_left.0),
            f64::from(bottom_right.1 - upper_left.1),
        );
        if fill {
            self.set_fill(style.color());
            self.context.fill_rect(x, y, w, h);
        } else {
            self.set_line_style(style);
            self.context.stroke_rect(x, y, w, h);
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let mut path = path.into_iter();
        self.context.begin_path();
        if let Some(start) = path.next() {
            self.set_line_style(style);
            self.context.move_to(f64::from(start.0), f64::from(start.1));
            for next in path {
                self.context.line_to(f64::from(next.0), f64::from(next.1));
            }
        }
        self.context.stroke();
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        if fill {
            self.set_fill(style.color());
        } else {
            self.set_line_style(style);
        }
        self.context.begin_path();
        self.context
            .arc(
                f64::from(center.0),
                f64::from(center.1),
                f64::from(radius),
                0.0,
                std::f64::consts::PI * 2.0,
            )
            .map_err(error_cast)?;
        if fill {
            self.context.fill();
        } else {
            self.context.stroke();
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let mut path = vert.into_iter();
        self.context.begin_path();
        if let Some(start) = path.next() {
            self.set_fill(style.color());
            self.context.move_to(f64::from(start.0), f64::from(start.1));
            for next in path {
                self.context.line_to(f64::from(next.0), f64::from(next.1));
            }
            self.context.close_path();
        }
        self.context.fill();
        Ok(())
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let degree = match style.transform() {
            FontTransform::None => 0.0,
            FontTransform::Rotate90 => 90.0,
            FontTransform::Rotate180 => 180.0,
            FontTransform::Rotate270 => 270.0,
        } / 180.0
            * std::f64::consts::PI;
        // The styles before `save`, so that `restore` brings back the styles kept.
        self.set_text_style(style);
        let (mut x, mut y) = (f64::from(pos.0), f64::from(pos.1));
        if degree != 0.0 {
            self.context.save();
            self.context.translate(x, y).map_err(error_cast)?;
            self.context.rotate(degree).map_err(error_cast)?;
            x = 0.0;
            y = 0.0;
        }
        self.context.fill_text(text, x, y).map_err(error_cast)?;
        if degree != 0.0 {
            self.context.restore();
        }
        Ok(())
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        let key: Key = (
            style.family().as_str().to_string(),
            font_style(style.style()),
            style.size().to_bits(),
            rotation(style.transform()),
            text.to_string(),
        );
        if let Some(size) = SIZES.with(|c| c.borrow().get(&key).copied()) {
            return Ok(size);
        }
        // plotters' own measure (the trait's default: the font's layout box).
        let layout = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let size = (
            ((layout.1).0 - (layout.0).0) as u32,
            ((layout.1).1 - (layout.0).1) as u32,
        );
        SIZES.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() >= KEPT {
                c.clear();
            }
            c.insert(key, size);
        });
        Ok(size)
    }
}
