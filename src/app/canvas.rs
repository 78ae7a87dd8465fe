//! The canvas backend the app draws on: plotters-canvas's [`CanvasBackend`] with its text
//! measure kept.
//!
//! plotters measures a text on the web by appending a `<span>` to the page and reading its
//! `offsetHeight` (`plotters::style::font::web`), which makes the browser recompute the style
//! and layout of the whole page for every axis label and every label placed by its size, at
//! every redraw (the route view's CPU profile showed `offsetHeight` among the top entries of a
//! slider step). The same text in the same font measures the same, so [`Canvas`] keeps each
//! measure: the first draw measures as plotters does, later draws read the kept size. The
//! pixels are the same; only the repeated layouts go.

use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind, FontStyle,
    FontTransform,
};
use plotters_canvas::CanvasBackend;
use std::cell::RefCell;
use std::collections::HashMap;
use web_sys::HtmlCanvasElement;

/// Most text sizes kept (the app's labels are a few hundred; a full cache starts afresh).
const KEPT: usize = 4096;

/// (family, style, size bits, rotation, text) → (width, height) [px].
type Key = (String, u8, u64, u8, String);

/// plotters-canvas's error type (not exported by name).
type CanvasError = <CanvasBackend as DrawingBackend>::ErrorType;

thread_local! {
    static SIZES: RefCell<HashMap<Key, (u32, u32)>> = RefCell::new(HashMap::new());
}

/// [`CanvasBackend`] with its text sizes kept from draw to draw.
pub struct Canvas(CanvasBackend);

impl Canvas {
    pub fn with_canvas_object(canvas: HtmlCanvasElement) -> Option<Canvas> {
        CanvasBackend::with_canvas_object(canvas).map(Canvas)
    }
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
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, style: BackendColor) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.draw_pixel(point, style)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.fill_polygon(vert, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.draw_text(text, style, pos)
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
        let size = self.0.estimate_text_size(text, style)?;
        SIZES.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() >= KEPT {
                c.clear();
            }
            c.insert(key, size);
        });
        Ok(size)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.0.blit_bitmap(pos, (iw, ih), src)
    }
}
