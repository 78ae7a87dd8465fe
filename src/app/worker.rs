//! The probability map's worker (issue 18), the side that runs in the Web Worker: a wasm of its
//! own (`src/map_worker.rs`, built for speed), loaded there by `assets/probability-worker.js`,
//! whose `main` calls [`serve`].
//!
//! A request `{id, scenario (JSON), samples, seed, sentAt or now}` starts a map
//! ([`Accumulator`]) and drops any map before it. The samples are taken in chunks, a first small one for a coarse map at
//! once (cut short at [`FIRST_MS`] when its samples run slowly, with the samples taken by then),
//! then larger ones; after each chunk the counts go back to the page
//! (`{id, taken, asked, kept, rejected, firstRejection, workerMs, mobile, failures}`). A chunk
//! is taken a sample at a time in slices of at most [`SLICE_MS`], each its own task (queued
//! through a `MessageChannel`, which has no timer's clamp), so a newer request is read within
//! a slice and replaces the map: an input change stops the old map's work at once, and the
//! page's next step does not wait for a core the old map holds.
//!
//! A request with `kind: "route"` (and the route's CSV, its direction) does the same for the
//! route's P(fail) ([`RouteAccumulator`]; `{kind, id, taken, kept, rejected, workerMs, fails,
//! modes, assessed}` back); the map's chunks go first while both run. `kind: "stop"` drops both.
//!
//! A map request that comes within [`DRAG_GAP_MS`] of the one before (a slider being dragged)
//! starts only after [`QUIET_MS`] with no newer one: the worker computes when the drag rests.

use crate::model::probability::{Accumulator, ProbabilityOptions};
use crate::route::probability::RouteAccumulator;
use crate::route::{Direction, RouteOptions};
use crate::scenario::Scenario;
use std::cell::{Cell, RefCell};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Samples in the first chunk: a coarse map (P in eighths, or coarser where [`FIRST_MS`] cuts
/// the chunk short) within about 20 ms of the worker's time once its code is warm. The first
/// samples after the worker loads run cold: 8 took 48 ms, 16 took 62 (medians of 8 pages,
/// 2026-12-20).
pub const FIRST_CHUNK: usize = 8;
/// The first counts go back once this long has passed since the map's first sample began [ms]
/// (checked after each sample, so up to a sample later), with the samples taken by then (at
/// least one), where [`FIRST_CHUNK`] takes longer: the first samples after the worker loads run
/// cold (4–21 ms each, traced). The page's first map was received 61.6–91.8 ms after its
/// request (median 73.3, 8 pages) against 60.8–115.6 (83.9) before this bound, the `sentAt`
/// start and the small warm-up tasks, and 48.0–112.5 (81.7) with the other two alone; the
/// coarse map's budget is 100 ms (issue 18; builds in turn, 2026-12-21, docs/performance.md).
/// Then the map follows at [`FIRST_CHUNK`] samples and every [`CHUNK`] after.
pub const FIRST_MS: f64 = 30.0;
/// Samples in every later chunk.
pub const CHUNK: usize = 32;
/// Samples per chunk of a route (each assesses every station).
pub const ROUTE_CHUNK: usize = 8;
/// The longest a slice of samples runs before the worker reads its messages [ms]; a slice
/// ends after the sample that passes it (a sample of the base case takes about 2 ms).
pub const SLICE_MS: f64 = 4.0;
/// A request less than this after the one before is part of a drag [ms] …
pub const DRAG_GAP_MS: f64 = 200.0;
/// … and waits this long for the next before it starts [ms]: while a slider is dragged the
/// worker leaves the machine's cores to the page (on a 2-core machine a computing worker makes
/// the page's tasks wait for the other core), and the map follows once the drag rests.
/// With 50 ms (and drags up to 100 ms a step) the probability e2e's steps, 40–60 ms apart,
/// often let the worker start between two steps: the drag's steps read 1.02–1.22× busier with
/// the map running than hidden (median of 9 runs 1.16×; p95 1.16–1.74×); with 150 ms (and
/// 200 ms) 0.97–1.11× (median of 9 runs 1.05×; p95 0.95–1.31×), 2026-12-20, 2 × AMD EPYC
/// (docs/performance.md).
pub const QUIET_MS: f64 = 150.0;
/// A request that is no part of a drag starts this long after the page sent it [ms] (its
/// `sentAt`), when its page's frame is drawn.
/// (A request that answers an input comes with `now`: the page sends it once that input's frame
/// and the next are drawn, `probability::follow`.)
pub const START_MS: f64 = 20.0;
/// A `pause` (the page has an input's frame to compute and draw) holds every sample for at
/// most this long [ms], or until the frame's request comes.
pub const PAUSE_MS: f64 = 100.0;

struct Job {
    id: f64,
    acc: Accumulator,
    spent_ms: f64,
    /// The counts go back when this many samples are taken.
    post_at: usize,
    /// When the map's first sample began [ms, `Date.now()`], until its first counts went back
    /// (the [`FIRST_MS`] bound); `None` before the first sample and after the first counts.
    first_from: Option<f64>,
    /// Whether any counts went back.
    posted: bool,
    /// Not before this time [ms, `Date.now()`]: [`QUIET_MS`] after a request that came within
    /// [`DRAG_GAP_MS`] of the one before, [`START_MS`] after the page's `sentAt` otherwise (at
    /// once for a request the page kept while the worker loaded or until its input's frames
    /// were drawn, `now: true`).
    start_after: f64,
}

struct RouteJob {
    id: f64,
    acc: RouteAccumulator,
    spent_ms: f64,
    post_at: usize,
}

thread_local! {
    static JOB: RefCell<Option<Job>> = const { RefCell::new(None) };
    static ROUTE_JOB: RefCell<Option<RouteJob>> = const { RefCell::new(None) };
    static STEP: RefCell<Option<Closure<dyn FnMut()>>> = const { RefCell::new(None) };
    /// The channel whose message runs the next slice at once (a zero timeout is clamped to
    /// 4 ms once nested).
    static NEXT: RefCell<Option<web_sys::MessageChannel>> = const { RefCell::new(None) };
    /// A step is queued on the channel.
    static QUEUED: Cell<bool> = const { Cell::new(false) };
    /// The timed step's handle.
    static TIMER: Cell<Option<i32>> = const { Cell::new(None) };
    /// When the last map request came [ms, `Date.now()`].
    static LAST_REQUEST: Cell<f64> = const { Cell::new(f64::NEG_INFINITY) };
    /// No sample before this time [ms, `Date.now()`] (a `pause`).
    static PAUSED_UNTIL: Cell<f64> = const { Cell::new(f64::NEG_INFINITY) };
    /// The warm-up's samples while they last ([`warm_up`]).
    static WARM: RefCell<Option<Accumulator>> = const { RefCell::new(None) };
}

fn scope() -> web_sys::DedicatedWorkerGlobalScope {
    js_sys::global().unchecked_into()
}

fn set(o: &js_sys::Object, k: &str, v: JsValue) {
    let _ = js_sys::Reflect::set(o, &JsValue::from_str(k), &v);
}

fn post(o: &js_sys::Object) {
    let _ = scope().post_message(o);
}

/// Answer requests from the page.
pub fn serve() {
    console_error_panic_hook::set_once();
    let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(|ev: web_sys::MessageEvent| receive(&ev.data()));
    scope().set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    STEP.with(|s| *s.borrow_mut() = Some(Closure::new(step)));
    if let Ok(channel) = web_sys::MessageChannel::new() {
        STEP.with(|s| {
            if let Some(c) = s.borrow().as_ref() {
                channel.port1().set_onmessage(Some(c.as_ref().unchecked_ref()));
            }
        });
        NEXT.with(|n| *n.borrow_mut() = Some(channel));
    }
    let ready = js_sys::Object::new();
    set(&ready, "ready", JsValue::TRUE);
    post(&ready);
    // A first map with the model's code not yet run took 80-110 ms to its coarse answer, one
    // after a slider step 50 (the engine compiles a wasm function at its first call and
    // optimises it once it is hot): throwaway samples of the base case warm it, each its own
    // task. A request that comes meanwhile waits for the one running, so each is small: on a
    // pitch grid of WARM_PITCH_STEP_DEG, a fifth of a sample, where a whole first sample took
    // 27-37 ms and held the page's first request that long (2026-12-21, docs/performance.md).
    let s = crate::presets::cohesive();
    let options = ProbabilityOptions {
        samples: WARM_SAMPLES,
        envelope: crate::model::envelope::EnvelopeOptions {
            pitch_step_deg: WARM_PITCH_STEP_DEG,
            ..Default::default()
        },
        ..ProbabilityOptions::default()
    };
    let warm = Accumulator::new(
        &Scenario {
            spreads: crate::scenario::spread::usual(&s),
            ..s
        },
        &options,
    );
    WARM.with(|w| *w.borrow_mut() = warm.ok());
    warm_later();
}

/// The throwaway samples that warm the worker's code: as many pitch slices as two samples of
/// the map's grid (81 pitches) take.
const WARM_SAMPLES: usize = 10;
/// Their pitch grid [°]: 17 pitches from −40° to 40°.
const WARM_PITCH_STEP_DEG: f64 = 5.0;

/// The next warm-up sample as a task of its own.
fn warm_later() {
    let warm = Closure::once_into_js(warm_up);
    let _ = scope().set_timeout_with_callback_and_timeout_and_arguments_0(warm.unchecked_ref(), 0);
}

/// One warm-up sample of the cohesive base case with the usual spreads, counted nowhere; none
/// once a request has come (its map warms the code as well).
fn warm_up() {
    let requested = JOB.with(|j| j.borrow().is_some()) || ROUTE_JOB.with(|j| j.borrow().is_some());
    let more = WARM.with(|w| {
        let mut w = w.borrow_mut();
        let Some(acc) = w.as_mut().filter(|_| !requested) else {
            *w = None;
            return false;
        };
        acc.run(acc.taken() + 1);
        if acc.done() {
            *w = None;
        }
        w.is_some()
    });
    if more {
        warm_later();
    }
}

fn receive(data: &JsValue) {
    let get = |k: &str| js_sys::Reflect::get(data, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED);
    let id = get("id").as_f64().unwrap_or(0.0);
    let options = ProbabilityOptions {
        samples: get("samples").as_f64().unwrap_or(0.0) as usize,
        seed: get("seed").as_f64().unwrap_or(1.0) as u64,
        ..ProbabilityOptions::default()
    };
    let text = get("scenario").as_string().unwrap_or_default();
    match get("kind").as_string().as_deref() {
        Some("pause") => {
            PAUSED_UNTIL.with(|p| p.set(js_sys::Date::now() + PAUSE_MS));
            return;
        }
        Some("stop") => {
            JOB.with(|j| *j.borrow_mut() = None);
            ROUTE_JOB.with(|j| *j.borrow_mut() = None);
            return;
        }
        Some("route") => {
            let csv = get("csv").as_string().unwrap_or_default();
            let direction = if get("direction").as_string().as_deref() == Some("reverse") {
                Direction::Reverse
            } else {
                Direction::Forward
            };
            let route_options = RouteOptions {
                direction,
                step_m: None,
            };
            let job = Scenario::from_json(&text).and_then(|s| {
                let route = crate::route::read(csv.as_bytes()).map_err(|e| e.to_string())?;
                RouteAccumulator::new(&s, route, &route_options, &options).map_err(|e| e.to_string())
            });
            match job {
                Ok(acc) => {
                    ROUTE_JOB.with(|j| {
                        *j.borrow_mut() = Some(RouteJob {
                            id,
                            acc,
                            spent_ms: 0.0,
                            post_at: ROUTE_CHUNK,
                        })
                    });
                    schedule();
                }
                Err(e) => {
                    ROUTE_JOB.with(|j| *j.borrow_mut() = None);
                    let o = js_sys::Object::new();
                    set(&o, "kind", "route".into());
                    set(&o, "id", id.into());
                    set(&o, "error", e.into());
                    post(&o);
                }
            }
            return;
        }
        _ => {}
    }
    let now = js_sys::Date::now();
    let dragging = now - LAST_REQUEST.with(|l| l.replace(now)) < DRAG_GAP_MS;
    // When the page sent it [ms, `Date.now()`, the same clock here]: a request that waited in
    // the queue (behind a warm-up sample) has waited its START_MS there already.
    let sent_at = get("sentAt")
        .as_f64()
        .filter(|t| t.is_finite() && *t <= now)
        .unwrap_or(now);
    let start_after = if dragging {
        now + QUIET_MS
    } else if get("now").is_truthy() {
        // Asked for while the worker loaded: the page's frame is long drawn.
        now
    } else {
        sent_at + START_MS
    };
    PAUSED_UNTIL.with(|p| p.set(f64::NEG_INFINITY));
    let job = Scenario::from_json(&text)
        .and_then(|s| Accumulator::new(&s, &options).map_err(|e| e.to_string()))
        .map(|acc| Job {
            id,
            acc,
            spent_ms: 0.0,
            post_at: FIRST_CHUNK,
            first_from: None,
            posted: false,
            start_after,
        });
    match job {
        Ok(job) => {
            JOB.with(|j| *j.borrow_mut() = Some(job));
            schedule();
        }
        Err(e) => {
            JOB.with(|j| *j.borrow_mut() = None);
            let o = js_sys::Object::new();
            set(&o, "id", id.into());
            set(&o, "error", e.into());
            post(&o);
        }
    }
}

/// The next step as the next task (unless one is queued already).
fn schedule() {
    if QUEUED.with(|q| q.replace(true)) {
        return;
    }
    let posted = NEXT.with(|n| {
        n.borrow()
            .as_ref()
            .is_some_and(|c| c.port2().post_message(&JsValue::NULL).is_ok())
    });
    if !posted {
        QUEUED.with(|q| q.set(false));
        schedule_in(0.0);
    }
}

/// The next step in `ms`, replacing any timed step before it (a request that ends a pause or
/// a wait brings its step forward).
fn schedule_in(ms: f64) {
    if let Some(h) = TIMER.with(|t| t.take()) {
        scope().clear_timeout_with_handle(h);
    }
    STEP.with(|s| {
        if let Some(c) = s.borrow().as_ref() {
            if let Ok(h) = scope()
                .set_timeout_with_callback_and_timeout_and_arguments_0(c.as_ref().unchecked_ref(), ms.ceil() as i32)
            {
                TIMER.with(|t| t.set(Some(h)));
            }
        }
    });
}

/// One slice of work, or a wait. A step may come twice (queued and timed): each looks at the
/// jobs afresh, so the second only does what is due.
fn step() {
    QUEUED.with(|q| q.set(false));
    if let Some(h) = TIMER.with(|t| t.take()) {
        scope().clear_timeout_with_handle(h);
    }
    let paused = PAUSED_UNTIL.with(|p| p.get()) - js_sys::Date::now();
    if paused > 0.0 {
        schedule_in(paused);
        return;
    }
    // A map asked for during a drag waits until the drag rests (nothing else runs meanwhile).
    let wait = JOB.with(|j| {
        j.borrow()
            .as_ref()
            .filter(|job| job.acc.taken() == 0)
            .map(|job| job.start_after - js_sys::Date::now())
            .filter(|w| *w > 0.0)
    });
    if let Some(w) = wait {
        schedule_in(w);
        return;
    }
    let map_more = map_step();
    // The route's chunk only when no map is running: the map is the one on screen.
    let route_more = if JOB.with(|j| j.borrow().is_none()) {
        route_step()
    } else {
        ROUTE_JOB.with(|j| j.borrow().is_some())
    };
    if map_more || route_more {
        schedule();
    }
}

/// One chunk of the route's samples, and its counts posted; whether more are to come.
fn route_step() -> bool {
    ROUTE_JOB.with(|j| {
        let mut j = j.borrow_mut();
        let Some(job) = j.as_mut() else { return false };
        let t0 = js_sys::Date::now();
        let mut result = Ok(());
        while result.is_ok() && job.acc.taken() < job.post_at && !job.acc.done() {
            result = job.acc.run(job.acc.taken() + 1);
            if js_sys::Date::now() - t0 >= SLICE_MS {
                break;
            }
        }
        job.spent_ms += js_sys::Date::now() - t0;
        if result.is_ok() && job.acc.taken() < job.post_at && !job.acc.done() {
            return true;
        }
        job.post_at = job.acc.taken() + ROUTE_CHUNK;
        let o = js_sys::Object::new();
        set(&o, "kind", "route".into());
        set(&o, "id", job.id.into());
        if let Err(e) = result {
            set(&o, "error", e.to_string().into());
            post(&o);
            *j = None;
            return false;
        }
        let c = job.acc.counts();
        set(&o, "taken", (job.acc.taken() as f64).into());
        set(&o, "kept", (c.kept as f64).into());
        set(&o, "rejected", (c.rejected as f64).into());
        set(&o, "workerMs", job.spent_ms.into());
        set(&o, "fails", js_sys::Uint32Array::from(c.fails).into());
        set(&o, "modes", js_sys::Uint32Array::from(c.modes).into());
        set(&o, "assessed", js_sys::Uint8Array::from(c.assessed).into());
        post(&o);
        let done = job.acc.done();
        if done {
            *j = None;
        }
        !done
    })
}

/// One chunk of the map's samples, and its counts posted; whether more are to come.
fn map_step() -> bool {
    JOB.with(|j| {
        let mut j = j.borrow_mut();
        let Some(job) = j.as_mut() else { return false };
        let t0 = js_sys::Date::now();
        let first_from = (!job.posted).then(|| *job.first_from.get_or_insert(t0));
        // The first counts are due at FIRST_MS after the first sample began, once one is taken.
        let due = |job: &Job, now: f64| {
            job.acc.taken() >= job.post_at
                || job.acc.done()
                || first_from.is_some_and(|f| job.acc.taken() > 0 && now - f >= FIRST_MS)
        };
        let mut now = t0;
        while !due(job, now) {
            job.acc.run(job.acc.taken() + 1);
            now = js_sys::Date::now();
            if now - t0 >= SLICE_MS {
                break;
            }
        }
        job.spent_ms += now - t0;
        if !due(job, now) {
            return true;
        }
        // After a first map cut short, the next at FIRST_CHUNK samples, then every CHUNK.
        job.post_at = if job.acc.taken() < FIRST_CHUNK {
            FIRST_CHUNK
        } else {
            job.acc.taken() + CHUNK
        };
        job.posted = true;
        job.first_from = None;
        let o = js_sys::Object::new();
        let (kept, rejected, first) = job.acc.kept();
        set(&o, "id", job.id.into());
        set(&o, "taken", (job.acc.taken() as f64).into());
        set(&o, "kept", (kept as f64).into());
        set(&o, "rejected", (rejected as f64).into());
        set(
            &o,
            "firstRejection",
            first.map(JsValue::from_str).unwrap_or(JsValue::NULL),
        );
        set(&o, "workerMs", job.spent_ms.into());
        set(&o, "mobile", js_sys::Uint32Array::from(job.acc.mobile_counts()).into());
        set(
            &o,
            "failures",
            js_sys::Uint8Array::from(&job.acc.failure_codes()[..]).into(),
        );
        post(&o);
        let done = job.acc.done();
        if done {
            *j = None;
        }
        !done
    })
}
