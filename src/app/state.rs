//! The app's state and its one frame loop: inputs change the scenario, and at the next
//! animation frame the latest valid scenario is computed and drawn. Input events that arrive
//! between two frames coalesce into one computation (stale states are dropped, never queued).

use crate::app::io;
use crate::chart::ChartGeometry;
use crate::model::envelope::Envelope;
use crate::model::stability::PointReport;
use crate::scenario::fields::{FieldSpec, FIELDS};
use crate::scenario::{FieldError, Scenario, SoilKind};
use crate::{presets, share};
use leptos::prelude::*;
use std::cell::Cell;
use std::sync::Arc;

/// Everything the components share. All fields are arena handles: `Copy`.
#[derive(Clone, Copy)]
pub struct AppState {
    /// The scenario as edited. May break a combination rule; then `problems` says which.
    pub scenario: RwSignal<Scenario>,
    /// Bumped when the scenario is replaced as a whole (preset, upload, link): inputs drop any
    /// text the user left in them.
    pub epoch: RwSignal<u64>,
    /// The last valid envelope: it stays on screen while an input is invalid.
    pub envelope: RwSignal<Option<Arc<Envelope>>>,
    /// The pinned baseline.
    pub baseline: RwSignal<Option<Arc<Envelope>>>,
    /// What is wrong with the current scenario (every field and combination).
    pub problems: RwSignal<Vec<FieldError>>,
    /// A message about a link or an upload.
    pub notice: RwSignal<Option<String>>,
    /// What the pointer is over.
    pub hover: RwSignal<Option<String>>,
    /// The explained point (pitch [°], strength [kPa or %]): it stays as the sliders move and
    /// is explained again with every scenario change.
    pub point: RwSignal<Option<(f64, f64)>>,
    /// A route station's own inputs (soil, roll, current, sensitivity), applied to the explained
    /// point while it is that station's (route_view).
    pub point_inputs: RwSignal<Option<crate::app::route_view::StationInputs>>,
    /// The explained point's breakdown, recomputed at each frame's work from `point`.
    pub selected: RwSignal<Option<Arc<PointReport>>>,
    /// The pitch sweep is running.
    pub playing: RwSignal<bool>,
    /// Where the plot area is on the canvas (device pixels).
    pub geometry: RwSignal<Option<ChartGeometry>>,
    /// Frames drawn so far (tests wait on it).
    pub frames: RwSignal<u64>,
    /// Bumped each time the scenario is written into the URL (once the inputs rest): the
    /// share bar's link follows it rather than every slider step.
    pub url_written: RwSignal<u64>,
    /// The chart's dynamic layer (curves, shading, marker) …
    pub canvas: NodeRef<leptos::html::Canvas>,
    /// … over its static layer (axes, grid, labels, legend).
    pub canvas_static: NodeRef<leptos::html::Canvas>,
    pub element_canvas: NodeRef<leptos::html::Canvas>,
    pub side_canvas: NodeRef<leptos::html::Canvas>,
    pub front_canvas: NodeRef<leptos::html::Canvas>,
    /// Each numeric field's value, in the order of [`FIELDS`]: one effect reads the scenario and
    /// sets a field's signal only when its value changed, so a slider step wakes only the
    /// views of its own field. (A memo per field, as before, re-ran each of some 150 memos of
    /// the number boxes, sliders and printed inputs at every step, to find them unchanged.)
    pub values: StoredValue<Vec<RwSignal<f64>>>,
    /// The soil's kind, for the views that only follow that (the clay-only sliders).
    pub soil_kind: Memo<SoilKind>,
}

/// The point explained when the app opens: level, at a middling strength.
pub const DEFAULT_POINT: (f64, f64) = (0.0, 30.0);

thread_local! {
    static FRAME_REQUESTED: Cell<bool> = const { Cell::new(false) };
    /// Work was done since the last animation frame: further work waits for the next one.
    static WORKED: Cell<bool> = const { Cell::new(false) };
    /// Work is waiting for the next frame, for this app. The app is kept with it, not taken
    /// from the frame's callback: a frame asked for by an app since unmounted (the component
    /// tests mount one app after another) would otherwise swallow the next app's work, which
    /// then never ran (the soil-switch test on CI, 2026-12-21: the figures stayed empty).
    static PENDING: Cell<Option<AppState>> = const { Cell::new(None) };
    static RECOMPUTE: Cell<bool> = const { Cell::new(false) };
    /// Time stamp of the oldest input event not yet drawn [ms since navigation].
    static INPUT_AT: Cell<Option<f64>> = const { Cell::new(None) };
    /// Generation of the last URL write request: the URL is written once the inputs rest.
    static URL_GENERATION: Cell<u64> = const { Cell::new(0) };
}

impl AppState {
    /// The state, opened on the scenario in the link, or the default preset with a message
    /// when the link cannot be read.
    pub fn new() -> AppState {
        let (scenario, notice) = match io::location_hash() {
            Some(h) if !h.trim_start_matches('#').is_empty() => match share::from_fragment(&h) {
                Ok(s) => (s, None),
                Err(e) => (
                    presets::cohesive(),
                    Some(format!(
                        "The link could not be read ({e}). Showing the default case instead."
                    )),
                ),
            },
            _ => (presets::cohesive(), None),
        };
        let values: Vec<RwSignal<f64>> = FIELDS.iter().map(|f| RwSignal::new((f.get)(&scenario))).collect();
        let scenario = RwSignal::new(scenario);
        let kept = values.clone();
        Effect::new(move |_| {
            scenario.with(|s| {
                for (f, v) in FIELDS.iter().zip(&kept) {
                    let x = (f.get)(s);
                    if v.get_untracked().to_bits() != x.to_bits() {
                        v.set(x);
                    }
                }
            })
        });
        AppState {
            scenario,
            epoch: RwSignal::new(0),
            envelope: RwSignal::new(None),
            baseline: RwSignal::new(None),
            problems: RwSignal::new(Vec::new()),
            notice: RwSignal::new(notice),
            hover: RwSignal::new(None),
            point: RwSignal::new(Some(DEFAULT_POINT)),
            point_inputs: RwSignal::new(None),
            selected: RwSignal::new(None),
            playing: RwSignal::new(false),
            geometry: RwSignal::new(None),
            frames: RwSignal::new(0),
            url_written: RwSignal::new(0),
            canvas: NodeRef::new(),
            canvas_static: NodeRef::new(),
            element_canvas: NodeRef::new(),
            side_canvas: NodeRef::new(),
            front_canvas: NodeRef::new(),
            values: StoredValue::new(values),
            soil_kind: Memo::new(move |_| scenario.with(|s| s.soil.kind)),
        }
    }

    /// The value of field `f` (one of [`FIELDS`]) as its own signal: it changes only when that
    /// field's value does.
    pub fn field_value(&self, f: &'static FieldSpec) -> ReadSignal<f64> {
        let i = FIELDS.iter().position(|g| std::ptr::eq(g, f)).unwrap_or(0);
        self.values
            .with_value(|v| v.get(i).copied())
            .unwrap_or_else(|| RwSignal::new(f64::NAN))
            .read_only()
    }

    /// Replace the whole scenario (preset, upload, link).
    pub fn replace(&self, s: Scenario) {
        self.playing.set(false);
        self.point.set(Some(DEFAULT_POINT));
        self.scenario.set(s);
        self.epoch.update(|e| *e += 1);
    }

    /// Note an input event's time stamp, for the input-to-drawing timing.
    pub fn note_input(time_stamp_ms: f64) {
        INPUT_AT.with(|c| {
            if c.get().is_none() {
                c.set(Some(time_stamp_ms));
                // The map's worker leaves the cores to this input's frame.
                crate::app::probability::pause();
            }
        });
    }

    /// Compute and draw: at once when nothing was done since the last animation frame,
    /// otherwise once at the next frame with the latest scenario (`recompute` when the scenario
    /// changed). So at most one computation runs per frame, and the states in between are
    /// dropped, never queued.
    pub fn schedule(self, recompute: bool) {
        if recompute {
            RECOMPUTE.with(|c| c.set(true));
        }
        if WORKED.with(|c| c.replace(true)) {
            PENDING.with(|c| c.set(Some(self)));
        } else {
            self.work();
        }
        self.request_frame();
    }

    fn request_frame(self) {
        if !FRAME_REQUESTED.with(|c| c.replace(true)) {
            request_animation_frame(move || self.on_frame());
        }
    }

    fn on_frame(self) {
        FRAME_REQUESTED.with(|c| c.set(false));
        WORKED.with(|c| c.set(false));
        if let Some(app) = PENDING.with(Cell::take) {
            WORKED.with(|c| c.set(true));
            app.work();
            app.request_frame();
        }
    }

    fn work(self) {
        // A frame may fire after the app was unmounted (tests mount and drop it): then there is
        // nothing to do.
        let Some(s) = self.scenario.try_get_untracked() else {
            return;
        };
        // The floor build (`--features floor`, issue 19 item 3): a slider step changes the input
        // and its number box, and the frame loop runs, but nothing is computed or drawn; the
        // timing is recorded as ever, so tests/e2e/compare.mjs can time the app against it.
        if cfg!(feature = "floor") {
            RECOMPUTE.with(|c| c.set(false));
            io::mark_first_chart();
            self.frames.update(|f| *f += 1);
            let input = INPUT_AT.with(|c| c.take());
            let t = io::now_ms();
            io::record_timing(io::Timing {
                compute_ms: 0.0,
                draw_ms: 0.0,
                static_drawn: false,
                views_ms: 0.0,
                input_to_drawn_ms: input.map(|i| t - i),
                kept: false,
                started_at_ms: t,
                input_at_ms: input,
            });
            return;
        }
        let t0 = io::now_ms();
        let mut computed = false;
        let mut kept = false;
        if RECOMPUTE.with(|c| c.replace(false)) {
            let env = match crate::app::other_model::take(&s) {
                Some(env) => {
                    kept = true;
                    Ok(env)
                }
                None => crate::envelope(&s),
            };
            match env {
                Ok(env) => {
                    self.envelope.set(Some(Arc::new(env)));
                    // Set only when there were problems: every field's mark subscribes to them.
                    if self.problems.with_untracked(|p| !p.is_empty()) {
                        self.problems.set(Vec::new());
                    }
                    self.write_url_later();
                    computed = true;
                    crate::app::probability::follow(self, &s, INPUT_AT.with(Cell::get).is_some());
                    crate::app::other_model::on_screen(&s, self.scenario);
                }
                Err(e) => self.problems.set(e.0),
            }
        }
        // The explained point, again for this scenario (an invalid scenario keeps the last).
        let point = self.point.get_untracked();
        let station = self.point_inputs.get_untracked().filter(|i| Some(i.point()) == point);
        let s = match station {
            Some(i) => i.apply(&s),
            None => s,
        };
        if let Some((p, x)) = point {
            if let Ok(r) = crate::check(&s, p, x.clamp(0.0, s.strength_max())) {
                self.selected.set(Some(Arc::new(r)));
            }
        }
        let t1 = io::now_ms();
        let chart = crate::app::chart_view::draw(self);
        crate::app::probability::draw_if_moved(self);
        let t2 = io::now_ms();
        crate::app::machine::draw(self, &s);
        let t3 = io::now_ms();
        self.frames.update(|f| *f += 1);
        let input = INPUT_AT.with(|c| c.take());
        if computed {
            io::record_timing(io::Timing {
                compute_ms: t1 - t0,
                draw_ms: t2 - t1,
                static_drawn: chart.static_drawn,
                views_ms: t3 - t2,
                input_to_drawn_ms: input.map(|t| t3 - t),
                kept,
                started_at_ms: t0,
                input_at_ms: input,
            });
        }
    }

    /// Write the scenario into the URL once the inputs have rested for 250 ms (the end of a
    /// drag), not on every slider step: it costs nothing during the drag.
    fn write_url_later(self) {
        let gen = io::next_generation(&URL_GENERATION);
        io::if_rested(&URL_GENERATION, gen, 250, move || {
            if let Some(s) = self.scenario.try_get_untracked() {
                if s.validate().is_ok() {
                    io::set_location_hash(&share::to_fragment(&s));
                    self.url_written.update(|n| *n += 1);
                }
            }
        });
    }
}

impl Default for AppState {
    fn default() -> Self {
        Self::new()
    }
}

/// Wire the state: every scenario change schedules a recomputation; baseline and selection
/// changes schedule a redraw; a window resize redraws.
pub fn connect(state: AppState) {
    Effect::new(move |_| {
        state.scenario.track();
        state.schedule(true);
    });
    Effect::new(move |_| {
        state.baseline.track();
        state.point.track();
        state.schedule(false);
    });
    let resize = window_event_listener(leptos::ev::resize, move |_| state.schedule(false));
    let hash = window_event_listener(leptos::ev::hashchange, move |_| {
        if let Some(h) = io::location_hash() {
            let current = share::to_fragment(&state.scenario.get_untracked());
            if h.trim_start_matches('#') != current {
                match share::from_fragment(&h) {
                    Ok(s) => state.replace(s),
                    Err(e) => state.notice.set(Some(format!(
                        "The link could not be read ({e}). The current case is kept."
                    ))),
                }
            }
        }
    });
    // Printing (the Report button or the browser's own Print): the chart and the views are
    // drawn again at their print sizes before the page is laid out for paper, and at their
    // screen sizes after (issue 16 item 12: no stretched canvas, a legend of at least 8 pt).
    let before_print = window_event_listener_untyped("beforeprint", move |_| {
        crate::app::observe::set_printing(true);
        state.work();
    });
    let after_print = window_event_listener_untyped("afterprint", move |_| {
        crate::app::observe::set_printing(false);
        state.schedule(false);
    });
    // The listeners live as long as the page.
    std::mem::forget(resize);
    std::mem::forget(hash);
    std::mem::forget(before_print);
    std::mem::forget(after_print);
}
