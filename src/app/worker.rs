//! The probability map's worker (issue 18), the side that runs in the Web Worker: a wasm of its
//! own (`src/map_worker.rs`, built for speed), loaded there by `assets/probability-worker.js`,
//! whose `main` calls [`serve`].
//!
//! A request `{id, scenario (JSON), samples, seed, sentAt or now}` starts a map
//! ([`Accumulator`]) and drops any map before it. The samples are taken in chunks, a first small one for a coarse map at
//! once (cut short at [`FIRST_MS`] when its samples run slowly, with the samples taken by then),
//! then larger ones; after each chunk the counts go back to the page
//! (`{id, taken, kept, rejected, firstRejection, workerMs, elapsedMs, workers, mobile,
//! failures}`). A chunk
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
//!
//! **Helpers.** On a machine of three cores or more ([`helpers_for`]), or as the page's
//! `?map-workers=N` asks, this worker (the main one) starts helper workers from the same loader
//! once its first map's first counts are sent, and shares each map with them by batches
//! ([`crate::model::probability::sampling::BATCH`] samples): it keeps the first batch, and
//! gives each ready helper [`HELPER_AHEAD`] at a time (`{kind: "share", id, scenario, samples,
//! seed, startAfter, batches}`, then `{kind: "assign", id, batches}`), taking the rest itself one
//! at a time. A helper takes its batches a sample a task and sends its counts back
//! (`{kind: "counts", id, taken, kept, rejected, firstRejection, spentMs, batchesDone, mobile,
//! modes}`) every [`HELPER_CHUNK`] samples; the main worker sends the page the sum, with
//! `workerMs` the workers' time summed, `elapsedMs` the time since the first sample began and
//! `workers`. The page pauses each helper on a line of its own (`helperPorts`, sent when they
//! start), and the main worker passes `stop` on. A helper that fails gives its batches back to
//! the queue and its counts are dropped.

use crate::model::probability::{batch_count, failure_codes_of, Accumulator, ProbabilityOptions, ShareCounts};
use crate::route::probability::RouteAccumulator;
use crate::route::{Direction, RouteOptions};
use crate::scenario::Scenario;
use std::cell::{Cell, RefCell};
use std::collections::VecDeque;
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
/// ends after the sample that passes it (a sample of the base case takes about 2 ms). While a
/// helper is ready (the helpers take the machine's other cores) the map's workers take one
/// sample a task; the route keeps these slices.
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
    /// Whether any counts went back (until then the [`FIRST_MS`] bound counts from `began`).
    posted: bool,
    /// Not before this time [ms, `Date.now()`]: [`QUIET_MS`] after a request that came within
    /// [`DRAG_GAP_MS`] of the one before, [`START_MS`] after the page's `sentAt` otherwise (at
    /// once for a request the page kept while the worker loaded or until its input's frames
    /// were drawn, `now: true`).
    start_after: f64,
    /// When the map's first sample began [ms, `Date.now()`]: its first counts' [`FIRST_MS`] and
    /// its elapsed time count from here.
    began: Option<f64>,
    /// The map's batches given to no worker yet, in order (the main worker's; a helper's
    /// batches come from the main worker, [`HELPER_AHEAD`] at most held at once).
    queue: VecDeque<usize>,
    /// The request's scenario (JSON), for the helpers that join the map (its options are the
    /// accumulator's).
    scenario: String,
    /// The samples taken when the counts last went back (a helper's: to post a done share once).
    posted_taken: usize,
}

impl Job {
    /// A map's job with no sample taken, no batch queued and no scenario kept for helpers.
    fn new(id: f64, acc: Accumulator, start_after: f64) -> Job {
        Job {
            id,
            acc,
            spent_ms: 0.0,
            post_at: FIRST_CHUNK,
            posted: false,
            start_after,
            began: None,
            queue: VecDeque::new(),
            scenario: String::new(),
            posted_taken: 0,
        }
    }
}

/// Whether a map's first counts are due by [`FIRST_MS`]: none went back yet, a sample is taken,
/// and the bound has passed since the first sample began.
fn first_due(job: &Job, taken: usize, now: f64) -> bool {
    !job.posted && taken > 0 && job.began.is_some_and(|b| now - b >= FIRST_MS)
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
    /// This worker is a helper: it takes the batches the main worker gives it and sends its
    /// counts there ([`share_step`]).
    static IS_HELPER: Cell<bool> = const { Cell::new(false) };
    /// The main worker's helpers ([`start_helpers`]).
    static HELPERS: RefCell<Vec<Helper>> = const { RefCell::new(Vec::new()) };
    /// The main worker's files (its JS glue and wasm), for its helpers, until they start.
    static FILES: RefCell<Option<(String, String)>> = const { RefCell::new(None) };
    /// The workers the page asked for (`?map-workers=N`), where it did.
    static WORKERS_ASKED: Cell<Option<usize>> = const { Cell::new(None) };
}

/// The most workers one map is shared between: the page's worker and its helpers (one per core
/// of the machine beyond two, `navigator.hardwareConcurrency`, [`helpers_for`]).
pub const MAX_WORKERS: usize = 4;
/// Batches a helper holds at once (the one it takes and the next), so that it never waits for
/// the main worker between two.
const HELPER_AHEAD: usize = 2;
/// A helper's counts go to the main worker every this many of its samples, and when its
/// batches are all taken (its first after [`FIRST_CHUNK`] samples or [`FIRST_MS`]).
const HELPER_CHUNK: usize = 16;

/// A helper as the main worker sees it: its worker, whether it is ready, and its share of the
/// current map.
struct Helper {
    worker: web_sys::Worker,
    ready: bool,
    /// The map its batches are for (its request's id; NaN for none).
    id: f64,
    /// The batches given it for that map, in order.
    batches: Vec<usize>,
    /// Its counts for that map as last sent, the batches of them taken whole, and its time.
    counts: ShareCounts,
    batches_done: usize,
    spent_ms: f64,
}

impl Helper {
    /// Its share set afresh for map `id` (NaN: none): no batch, no counts, no time. Returns the
    /// batches it held.
    fn reset(&mut self, id: f64) -> Vec<usize> {
        self.id = id;
        self.counts = ShareCounts::default();
        self.batches_done = 0;
        self.spent_ms = 0.0;
        std::mem::take(&mut self.batches)
    }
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

/// A map request refused: `{id, error}`.
fn post_error(id: f64, e: String) {
    let o = js_sys::Object::new();
    set(&o, "id", id.into());
    set(&o, "error", e.into());
    post(&o);
}

/// A message's `Uint32Array` field as numbers (none where the field is no such array): the
/// counts both sides of the worker read.
pub fn u32s(field: JsValue) -> Vec<u32> {
    field
        .dyn_into::<js_sys::Uint32Array>()
        .map(|a| a.to_vec())
        .unwrap_or_default()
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
    // The files this worker was loaded from, and its part (`assets/probability-worker.js`).
    let files = js_sys::Reflect::get(&js_sys::global(), &"mapWorker".into()).unwrap_or(JsValue::UNDEFINED);
    let field = |k: &str| js_sys::Reflect::get(&files, &k.into()).unwrap_or(JsValue::UNDEFINED);
    let ready = js_sys::Object::new();
    set(&ready, "ready", JsValue::TRUE);
    if field("helper").is_truthy() {
        IS_HELPER.with(|h| h.set(true));
        // The page's own line to this helper, for its pauses (no detour through the main
        // worker, which reads its messages only between its slices).
        if let Ok(port) = field("page").dyn_into::<web_sys::MessagePort>() {
            let on_message =
                Closure::<dyn FnMut(web_sys::MessageEvent)>::new(|ev: web_sys::MessageEvent| receive(&ev.data()));
            port.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            on_message.forget();
        }
    } else if let (Some(js), Some(wasm)) = (field("js").as_string(), field("wasm").as_string()) {
        // The helpers start with the first map's first counts ([`post_map`]).
        FILES.with(|f| *f.borrow_mut() = Some((js, wasm)));
        let asked = field("workers").as_f64().filter(|n| n.is_finite() && *n >= 1.0);
        WORKERS_ASKED.with(|w| w.set(asked.map(|n| n as usize)));
    }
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

/// The helpers for a machine of `cores` cores: one per core beyond two (the page's main thread
/// keeps one, the main worker takes another), up to [`MAX_WORKERS`] workers in all.
///
/// On this project's 2-core VM a helper had the map's 500 samples done in 0.67x the time
/// (median 529.5 against 794.5 ms), but the first slider step after a map started was busier
/// in each of nine pairs, by 0.3-4.6 ms (median 1.9), than with the main worker alone (both
/// cores taken when the input came), and the workers' time summed 1.21x (each runs slower
/// with the other beside it); so a 2-core machine gets none (2026-12-21, docs/performance.md).
/// `?map-workers=N` in the page's address asks for N workers.
pub fn helpers_for(cores: f64) -> usize {
    if cores.is_finite() {
        (cores.clamp(2.0, (MAX_WORKERS + 1) as f64) as usize) - 2
    } else {
        0
    }
}

/// Start the main worker's helpers ([`helpers_for`], or as the page asked), each a worker of
/// its own loading the same wasm. A helper that cannot start leaves the
/// map to fewer workers; with none the main worker takes every batch itself.
///
/// Each helper also gets one end of a channel whose other end, returned here, goes to the
/// page: the page's pauses reach the helpers at once.
fn start_helpers(js: &str, wasm: &str) -> js_sys::Array {
    let page_ports = js_sys::Array::new();
    let global = js_sys::global();
    let cores = js_sys::Reflect::get(&global, &"navigator".into())
        .and_then(|n| js_sys::Reflect::get(&n, &"hardwareConcurrency".into()))
        .ok()
        .and_then(|c| c.as_f64())
        .unwrap_or(1.0);
    let count = match WORKERS_ASKED.with(|w| w.get()) {
        Some(n) => n.clamp(1, MAX_WORKERS) - 1,
        None => helpers_for(cores),
    };
    // The loader's own address (this worker's script), which the helpers load too.
    let Some(script) = js_sys::Reflect::get(&global, &"location".into())
        .and_then(|l| js_sys::Reflect::get(&l, &"href".into()))
        .ok()
        .and_then(|h| h.as_string())
    else {
        return page_ports;
    };
    for index in 0..count {
        let opts = web_sys::WorkerOptions::new();
        opts.set_type(web_sys::WorkerType::Module);
        let (Ok(worker), Ok(channel)) = (
            web_sys::Worker::new_with_options(&script, &opts),
            web_sys::MessageChannel::new(),
        ) else {
            return page_ports;
        };
        let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |ev: web_sys::MessageEvent| {
            from_helper(index, &ev.data())
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        on_message.forget();
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |_: web_sys::Event| helper_failed(index));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        on_error.forget();
        let init = js_sys::Object::new();
        set(&init, "js", js.into());
        set(&init, "wasm", wasm.into());
        set(&init, "helper", JsValue::TRUE);
        set(&init, "page", channel.port1().into());
        if worker
            .post_message_with_transfer(&init, &js_sys::Array::of1(&channel.port1()))
            .is_err()
        {
            return page_ports;
        }
        page_ports.push(&channel.port2());
        HELPERS.with(|h| {
            h.borrow_mut().push(Helper {
                worker,
                ready: false,
                id: f64::NAN,
                batches: Vec::new(),
                counts: ShareCounts::default(),
                batches_done: 0,
                spent_ms: 0.0,
            })
        });
    }
    page_ports
}

/// A message to every ready helper.
fn to_helpers(o: &js_sys::Object) {
    HELPERS.with(|h| {
        for helper in h.borrow().iter().filter(|h| h.ready) {
            let _ = helper.worker.post_message(o);
        }
    });
}

/// A helper's message in the main worker: it is ready, or its counts for a map.
fn from_helper(index: usize, data: &JsValue) {
    let get = |k: &str| js_sys::Reflect::get(data, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED);
    let num = |k: &str| get(k).as_f64().unwrap_or(0.0);
    if get("ready").is_truthy() {
        HELPERS.with(|h| {
            if let Some(helper) = h.borrow_mut().get_mut(index) {
                helper.ready = true;
            }
        });
        share_out();
        return;
    }
    if get("error").is_truthy() {
        return helper_failed(index);
    }
    let id = num("id");
    let current = JOB.with(|j| j.borrow().as_ref().map(|job| job.id)) == Some(id);
    if !current {
        return;
    }
    // Four counts a cell; `chunks_exact(4)` gives slices of four, so the indices hold.
    let modes = u32s(get("modes"))
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    HELPERS.with(|h| {
        if let Some(helper) = h.borrow_mut().get_mut(index).filter(|helper| helper.id == id) {
            helper.counts = ShareCounts {
                taken: num("taken") as usize,
                kept: num("kept") as usize,
                rejected: num("rejected") as usize,
                first_rejection: get("firstRejectionAt")
                    .as_f64()
                    .map(|at| at as usize)
                    .zip(get("firstRejection").as_string()),
                mobile: u32s(get("mobile")),
                modes,
            };
            helper.batches_done = num("batchesDone") as usize;
            helper.spent_ms = num("spentMs");
        }
    });
    share_out();
    // The counts go on to the page when they are due (the main worker's own slice may be
    // waiting, or its share taken), but not while the page's input frame holds a pause: the
    // next step after it posts them.
    let now = js_sys::Date::now();
    if PAUSED_UNTIL.with(|p| p.get()) > now {
        schedule_in(PAUSED_UNTIL.with(|p| p.get()) - now);
        return;
    }
    JOB.with(|j| {
        let mut j = j.borrow_mut();
        let Some(job) = j.as_mut() else { return };
        if due(job, now) {
            post_map(&mut j);
        }
    });
}

/// A helper that stopped (its script not found, a panic): the batches given it go back to
/// the map's queue, its counts are dropped, and the map goes on with the workers left.
fn helper_failed(index: usize) {
    let lost = HELPERS.with(|h| {
        let mut h = h.borrow_mut();
        let helper = h.get_mut(index)?;
        helper.ready = false;
        let id = helper.id;
        Some((id, helper.reset(f64::NAN)))
    });
    let Some((id, batches)) = lost else { return };
    JOB.with(|j| {
        if let Some(job) = j.borrow_mut().as_mut().filter(|job| job.id == id) {
            for b in batches.into_iter().rev() {
                job.queue.push_front(b);
            }
        }
    });
    schedule();
}

/// Give the ready helpers batches of the current map: a helper new to it gets the request and
/// up to [`HELPER_AHEAD`] batches (none where the queue is empty), one that holds fewer than
/// that untaken gets more, while the queue lasts.
fn share_out() {
    JOB.with(|j| {
        let mut j = j.borrow_mut();
        let Some(job) = j.as_mut() else { return };
        HELPERS.with(|h| {
            for helper in h.borrow_mut().iter_mut().filter(|h| h.ready) {
                let new = helper.id != job.id;
                if new {
                    helper.reset(job.id);
                }
                let mut given = Vec::new();
                while helper.batches.len().saturating_sub(helper.batches_done) < HELPER_AHEAD {
                    let Some(b) = job.queue.pop_front() else { break };
                    helper.batches.push(b);
                    given.push(b);
                }
                // A helper new to the map always gets its request, with no batch where the
                // queue is empty: it drops the map before, and later batches come as `assign`.
                if given.is_empty() && !new {
                    continue;
                }
                let o = js_sys::Object::new();
                set(&o, "kind", (if new { "share" } else { "assign" }).into());
                set(&o, "id", job.id.into());
                if new {
                    let o_ = job.acc.options();
                    set(&o, "scenario", job.scenario.as_str().into());
                    set(&o, "samples", (o_.samples as f64).into());
                    set(&o, "seed", (o_.seed as f64).into());
                    set(&o, "startAfter", job.start_after.into());
                }
                let list = js_sys::Array::new();
                for b in given {
                    list.push(&(b as f64).into());
                }
                set(&o, "batches", list.into());
                let _ = helper.worker.post_message(&o);
            }
        });
    });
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
            // (The page pauses the helpers on their own lines, `helperPorts`.)
            PAUSED_UNTIL.with(|p| p.set(js_sys::Date::now() + PAUSE_MS));
            return;
        }
        Some("stop") => {
            JOB.with(|j| *j.borrow_mut() = None);
            ROUTE_JOB.with(|j| *j.borrow_mut() = None);
            stop_helpers();
            return;
        }
        Some("share") => return receive_share(data, id, &options, &text),
        Some("assign") => {
            JOB.with(|j| {
                if let Some(job) = j.borrow_mut().as_mut().filter(|job| job.id == id) {
                    for b in batches_of(data) {
                        job.acc.assign(b);
                    }
                }
            });
            schedule();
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
        .and_then(|s| Accumulator::share(&s, &options).map_err(|e| e.to_string()))
        .map(|mut acc| {
            // The main worker keeps the first batch: its code is warm, and the first map
            // needs no helper's message.
            acc.assign(0);
            acc
        })
        .map(|acc| Job {
            queue: (1..batch_count(options.samples)).collect(),
            scenario: text.clone(),
            ..Job::new(id, acc, start_after)
        });
    match job {
        Ok(job) => {
            JOB.with(|j| *j.borrow_mut() = Some(job));
            share_out();
            schedule();
        }
        Err(e) => {
            JOB.with(|j| *j.borrow_mut() = None);
            stop_helpers();
            post_error(id, e);
        }
    }
}

/// The helpers drop their maps (a `stop`, or a request refused).
fn stop_helpers() {
    let o = js_sys::Object::new();
    set(&o, "kind", "stop".into());
    to_helpers(&o);
    HELPERS.with(|h| {
        for helper in h.borrow_mut().iter_mut() {
            helper.reset(f64::NAN);
        }
    });
}

/// The batch numbers of a `share` or `assign` message.
fn batches_of(data: &JsValue) -> Vec<usize> {
    js_sys::Reflect::get(data, &"batches".into())
        .ok()
        .map(|b| {
            js_sys::Array::from(&b)
                .iter()
                .filter_map(|v| v.as_f64())
                .map(|v| v as usize)
                .collect()
        })
        .unwrap_or_default()
}

/// A helper's share of a map, from the main worker: the request and its first batches, to be
/// taken from `startAfter` on. It replaces any share before it.
fn receive_share(data: &JsValue, id: f64, options: &ProbabilityOptions, text: &str) {
    let start_after = js_sys::Reflect::get(data, &"startAfter".into())
        .ok()
        .and_then(|v| v.as_f64())
        .unwrap_or_else(js_sys::Date::now);
    PAUSED_UNTIL.with(|p| p.set(f64::NEG_INFINITY));
    let job = Scenario::from_json(text)
        .and_then(|s| Accumulator::share(&s, options).map_err(|e| e.to_string()))
        .map(|mut acc| {
            for b in batches_of(data) {
                acc.assign(b);
            }
            Job::new(id, acc, start_after)
        });
    match job {
        Ok(job) => {
            JOB.with(|j| *j.borrow_mut() = Some(job));
            schedule();
        }
        Err(e) => {
            JOB.with(|j| *j.borrow_mut() = None);
            post_error(id, e);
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
    if IS_HELPER.with(|h| h.get()) {
        if share_step() {
            schedule();
        }
        return;
    }
    let map_more = map_step();
    // The route's chunk only when the map has no sample left for this worker: the map is the
    // one on screen (its helpers may still be taking theirs).
    let route_more = if map_more {
        ROUTE_JOB.with(|j| j.borrow().is_some())
    } else {
        route_step()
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

/// The map's samples taken over every worker, and whether every batch is taken.
fn totals(job: &Job) -> (usize, bool) {
    HELPERS.with(|h| {
        let h = h.borrow();
        let share = || h.iter().filter(|x| x.id == job.id);
        let taken = job.acc.taken() + share().map(|x| x.counts.taken).sum::<usize>();
        let done = job.queue.is_empty() && job.acc.done() && share().all(|x| x.batches_done >= x.batches.len());
        (taken, done)
    })
}

/// Whether the map's counts are due to go back: at its next post's sample count (over every
/// worker), when every batch is taken, or at [`FIRST_MS`] after its first sample began for
/// its first counts (once a sample is taken).
fn due(job: &Job, now: f64) -> bool {
    let (taken, done) = totals(job);
    taken >= job.post_at || done || first_due(job, taken, now)
}

/// Whether the main worker has samples of its own left to take (its batch, or one queued).
fn own_work(job: &Job) -> bool {
    !(job.acc.done() && job.queue.is_empty())
}

/// One slice of the map's samples in the main worker, taking a queued batch whenever its own
/// are taken, and the counts posted when due; whether it has more to take.
fn map_step() -> bool {
    JOB.with(|j| {
        let mut j = j.borrow_mut();
        let Some(job) = j.as_mut() else { return false };
        let t0 = js_sys::Date::now();
        job.began.get_or_insert(t0);
        // With helpers, which share the machine's cores, one sample a task as theirs: a pause
        // is read within a sample.
        let slice = if HELPERS.with(|h| h.borrow().iter().any(|x| x.ready)) {
            0.0
        } else {
            SLICE_MS
        };
        let mut now = t0;
        while !due(job, now) {
            if job.acc.done() {
                match job.queue.pop_front() {
                    Some(b) => job.acc.assign(b),
                    None => break,
                }
            }
            job.acc.run(job.acc.taken() + 1);
            now = js_sys::Date::now();
            if now - t0 >= slice {
                break;
            }
        }
        job.spent_ms += now - t0;
        if due(job, now) {
            post_map(&mut j);
        }
        j.as_ref().is_some_and(own_work)
    })
}

/// The map's counts over every worker to the page (and the job dropped once every batch is
/// taken): `{id, taken, kept, rejected, firstRejection, workerMs (summed over the workers),
/// elapsedMs (since the first sample began), workers, mobile, failures}`; the helpers start
/// after the first.
fn post_map(j: &mut Option<Job>) {
    let Some(job) = j.as_mut() else { return };
    let now = js_sys::Date::now();
    let mut sum = job.acc.share_counts();
    let (mut spent, mut workers) = (job.spent_ms, 1);
    HELPERS.with(|h| {
        for helper in h.borrow().iter().filter(|x| x.id == job.id && !x.batches.is_empty()) {
            sum.add(&helper.counts);
            spent += helper.spent_ms;
            workers += 1;
        }
    });
    let (_, done) = totals(job);
    // After a first map cut short, the next at FIRST_CHUNK samples, then every CHUNK.
    job.post_at = if sum.taken < FIRST_CHUNK {
        FIRST_CHUNK
    } else {
        sum.taken + CHUNK
    };
    job.posted = true;
    let o = js_sys::Object::new();
    set(&o, "id", job.id.into());
    set(&o, "taken", (sum.taken as f64).into());
    set(&o, "kept", (sum.kept as f64).into());
    set(&o, "rejected", (sum.rejected as f64).into());
    set(
        &o,
        "firstRejection",
        sum.first_rejection
            .as_ref()
            .map(|(_, e)| JsValue::from_str(e))
            .unwrap_or(JsValue::NULL),
    );
    set(&o, "workerMs", spent.into());
    set(&o, "elapsedMs", (now - job.began.unwrap_or(now)).into());
    set(&o, "workers", f64::from(workers).into());
    set(&o, "mobile", js_sys::Uint32Array::from(&sum.mobile[..]).into());
    set(
        &o,
        "failures",
        js_sys::Uint8Array::from(&failure_codes_of(&sum.modes)[..]).into(),
    );
    post(&o);
    // The helpers start once the first map's first counts have gone back: their loading and
    // warm-up would hold the cores from the first map (two pages each: its counts came
    // 80-130 ms after the request with the helpers started as the box opened, 72-77 ms with
    // none).
    if let Some((js, wasm)) = FILES.with(|f| f.borrow_mut().take()) {
        let ports = start_helpers(&js, &wasm);
        if ports.length() > 0 {
            let o = js_sys::Object::new();
            set(&o, "helperPorts", ports.clone().into());
            let _ = scope().post_message_with_transfer(&o, &ports);
        }
    }
    if done {
        *j = None;
    }
}

/// One slice of a helper's share, and its counts sent to the main worker when due (every
/// [`HELPER_CHUNK`] samples, the first at [`FIRST_CHUNK`] or [`FIRST_MS`], and when its batches
/// are taken); whether it has more to take. Its job stays for the batches still to come.
fn share_step() -> bool {
    JOB.with(|j| {
        let mut j = j.borrow_mut();
        let Some(job) = j.as_mut() else { return false };
        let t0 = js_sys::Date::now();
        job.began.get_or_insert(t0);
        let due = |job: &Job, now: f64| {
            let taken = job.acc.taken();
            taken >= job.post_at || (job.acc.done() && taken != job.posted_taken) || first_due(job, taken, now)
        };
        // One sample a task: a pause from the page is read within a sample.
        let mut now = t0;
        if !due(job, now) && !job.acc.done() {
            job.acc.run(job.acc.taken() + 1);
            now = js_sys::Date::now();
        }
        job.spent_ms += now - t0;
        if due(job, now) {
            let taken = job.acc.taken();
            job.post_at = if taken < FIRST_CHUNK {
                FIRST_CHUNK
            } else {
                taken + HELPER_CHUNK
            };
            job.posted = true;
            job.posted_taken = taken;
            let c = job.acc.share_counts();
            let o = js_sys::Object::new();
            set(&o, "kind", "counts".into());
            set(&o, "id", job.id.into());
            set(&o, "taken", (c.taken as f64).into());
            set(&o, "kept", (c.kept as f64).into());
            set(&o, "rejected", (c.rejected as f64).into());
            // The first refusal with its sample index: the main worker keeps the lowest.
            let (at, first) = c
                .first_rejection
                .map_or((JsValue::NULL, JsValue::NULL), |(at, e)| ((at as f64).into(), e.into()));
            set(&o, "firstRejection", first);
            set(&o, "firstRejectionAt", at);
            set(&o, "spentMs", job.spent_ms.into());
            set(&o, "batchesDone", (job.acc.batches_taken() as f64).into());
            set(&o, "mobile", js_sys::Uint32Array::from(&c.mobile[..]).into());
            let modes: Vec<u32> = c.modes.iter().flatten().copied().collect();
            set(&o, "modes", js_sys::Uint32Array::from(&modes[..]).into());
            post(&o);
        }
        !job.acc.done()
    })
}
