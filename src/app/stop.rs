//! A stop explained (issue 17 item 3; thesis §8.3): where and how the trencher stopped (pitch,
//! roll, current, the tool) and what happened; on "Explain", the strengths at that pitch
//! consistent with it and a tornado of the inputs ± 10 % (`model::back_analysis`), drawn as
//! HTML on one strength axis. The boxes follow the app's inputs until typed in; a bad entry is
//! refused with its field, unit and range, and the last answer stays.

use crate::app::{io, AppState};
use crate::model::back_analysis::{explain_stop, Observed, StopAnalysis, TornadoBar};
use crate::scenario::fields::{self, fmt_num, fmt_readable};
use crate::scenario::Scenario;
use leptos::prelude::*;
use std::sync::Arc;

/// The stop's own numeric inputs, scenario fields (`--set` keys), in the order shown.
const KEYS: [&str; 3] = ["roll_deg", "current_speed_ms", "current_angle_deg"];

/// What the picker says for each outcome.
fn observed_text(o: Observed) -> &'static str {
    match o {
        Observed::Sank => "sank",
        Observed::DugIn => "dug in",
        Observed::OnIce => "slid on the surface (“on ice”)",
        Observed::Drove => "drove on",
    }
}

/// The scenario with the stop's inputs applied, and the pitch; or every problem, by field.
fn stop_case(
    s: &Scenario,
    pitch: &str,
    values: &[String],
    tool: bool,
) -> Result<(Scenario, f64), Vec<(String, String)>> {
    let mut t = s.clone();
    t.tool.active = tool;
    let mut errors = Vec::new();
    for (key, raw) in KEYS.iter().zip(values) {
        let Some(f) = fields::find(key) else { continue };
        let v = raw.trim().parse::<f64>().unwrap_or(f64::NAN);
        match f.problem(v) {
            Some(p) => errors.push((key.to_string(), p)),
            None => (f.set)(&mut t, v),
        }
    }
    // The chart's pitch axis, as explain_stop checks it; here too, to name every problem at once.
    let p = pitch.trim().parse::<f64>().unwrap_or(f64::NAN);
    if !p.is_finite() {
        errors.push((
            "pitch".into(),
            "Pitch must be a finite number; allowed -40 … 40 °".into(),
        ));
    } else if !(-40.0..=40.0).contains(&p) {
        errors.push((
            "pitch".into(),
            format!("Pitch = {} ° is out of range; allowed -40 … 40 °", fmt_num(p)),
        ));
    }
    if errors.is_empty() {
        Ok((t, p))
    } else {
        Err(errors)
    }
}

/// The answer with what it was asked for, as it is shown.
struct Answer {
    a: StopAnalysis,
    asked: String,
    ms: f64,
}

/// The shared strength axis of the tornado: every interval's ends padded, within the soil's
/// axis, and the tick step.
fn axis(a: &StopAnalysis, max: f64) -> (f64, f64, f64) {
    let hulls = a.tornado.iter().flat_map(|b| [b.at_low, b.at_high]).flatten();
    let ends = a.intervals.iter().copied().chain(hulls).flatten();
    let (lo, hi) = ends.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, max) };
    let pad = ((hi - lo) * 0.1).max(1.0);
    let (lo, hi) = ((lo - pad).max(0.0), (hi + pad).min(max));
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    (lo, hi, step)
}

fn hull_attr(h: Option<[f64; 2]>) -> String {
    h.map(|[l, h]| format!("{l} {h}")).unwrap_or_else(|| "none".into())
}

fn range_text(h: Option<[f64; 2]>, unit: &str) -> String {
    h.map(|[l, h]| format!("{l:.1}–{h:.1} {unit}"))
        .unwrap_or_else(|| "none".into())
}

/// The answer on screen: the intervals in a sentence, then the tornado.
fn answer_view(ans: &Answer) -> impl IntoView + use<> {
    let a = &ans.a;
    let (name, unit) = (a.strength_name, a.strength_unit);
    let max = a.soil.strength_max();
    let (lo, hi, step) = axis(a, max);
    let pct = move |x: f64| 100.0 * (x - lo) / (hi - lo);
    let span = move |class: &'static str, [l, h]: [f64; 2]| {
        let (l, h) = (pct(l.max(lo)), pct(h.min(hi)));
        view! { <span class=class style=format!("left:{l}%;width:{}%", h - l)></span> }
    };
    let outcome = a.observed.failure().label();
    let intervals = if a.intervals.is_empty() {
        view! {
            <p class="stop-none">{format!(
                "No {name} from 0 to {max} {unit} at pitch {:.1}° gives “{outcome}” by the model: with these inputs the stop is not explained.",
                a.pitch_deg
            )}</p>
        }
        .into_any()
    } else {
        view! {
            <p>{format!("{name} consistent with it ({outcome}): ")}
                <span class="stop-intervals">{a.intervals.iter().map(|&[l, h]| view! {
                    <span class="stop-interval" data-lo=l.to_string() data-hi=h.to_string()>{format!("{l:.1}–{h:.1} {unit}")}</span>
                }).collect_view()}</span>
            </p>
        }
        .into_any()
    };
    let base = a.intervals.clone();
    let bar = |b: &TornadoBar| {
        let seg = |class: &'static str, h: Option<[f64; 2]>| match h {
            Some(h) => span(class, h).into_any(),
            None => view! { <span class=format!("{class} tb-nil")>"none"</span> }.into_any(),
        };
        let title = format!(
            "{} at {} {u}: {}; at {} {u}: {}",
            b.label,
            fmt_readable(b.low_value),
            range_text(b.at_low, unit),
            fmt_readable(b.high_value),
            range_text(b.at_high, unit),
            u = b.unit
        );
        view! {
            <div class="tornado-bar" data-key=b.key data-low=hull_attr(b.at_low) data-high=hull_attr(b.at_high)
                data-effect=b.effect.to_string() title=title>
                <div class="tb-label">{format!("{} [{}]", b.label, b.unit)}
                    <span class="tb-steps">{format!(" {} ↔ {}", fmt_readable(b.low_value), fmt_readable(b.high_value))}</span>
                </div>
                <div class="tb-track">
                    {base.iter().map(|&iv| span("tb-base", iv)).collect_view()}
                    {seg("tb-seg tb-low", b.at_low)}
                    {seg("tb-seg tb-high", b.at_high)}
                </div>
            </div>
        }
    };
    let first = (lo / step).ceil() as i64;
    let ticks = (first..).map(|k| k as f64 * step).take_while(|&x| x <= hi + 1e-9);
    view! {
        <p class="stop-asked">{ans.asked.clone()}</p>
        <div id="stop-intervals">{intervals}</div>
        <h3 id="stop-tornado-title">{format!(
            "Consistent {name} [{unit}] at pitch {:.1}° for each input ± {:.0} %",
            a.pitch_deg,
            100.0 * a.step_fraction
        )}</h3>
        <div id="stop-tornado" class="tornado" data-lo=lo.to_string() data-hi=hi.to_string()>
            {a.tornado.iter().map(bar).collect_view()}
            <div class="tornado-axis">
                <div class="tb-label">{format!("{name} [{unit}]")}</div>
                <div class="tb-track">{ticks.map(|x| view! {
                    <span class="tb-tick" style=format!("left:{}%", pct(x))>{fmt_num(x)}</span>
                }).collect_view()}</div>
            </div>
        </div>
        <p class="stop-note">{if a.tornado.is_empty() {
            "No input moves it. "
        } else {
            "Each row: the strengths consistent with the stop with the input stepped down (upper bar, its first value) and up (lower bar), the largest effect first; grey: with the inputs as entered; “none”: no strength gives it. "
        }}<span id="stop-time">{format!("Computed in {:.0} ms.", ans.ms)}</span></p>
    }
}

#[component]
pub fn Stop(state: AppState) -> impl IntoView {
    let pitch = RwSignal::new(String::new());
    let values: [RwSignal<String>; 3] = std::array::from_fn(|_| RwSignal::new(String::new()));
    let tool = RwSignal::new(true);
    let observed = RwSignal::new(Observed::DugIn);
    let errors: RwSignal<Vec<(String, String)>> = RwSignal::new(Vec::new());
    let answer: RwSignal<Option<Arc<Answer>>> = RwSignal::new(None);
    let busy = RwSignal::new(false);
    // The boxes follow the app's inputs (each box when its input changes) and the explained
    // point's pitch, as the point form does; typed text stays until the input moves.
    for (key, text) in KEYS.into_iter().zip(values) {
        if let Some(f) = fields::find(key) {
            let v = Memo::new(move |_| state.scenario.with(|s| (f.get)(s)));
            Effect::new(move |_| text.set(fmt_num(v.get())));
        }
    }
    let active = Memo::new(move |_| state.scenario.with(|s| s.tool.active));
    Effect::new(move |_| tool.set(active.get()));
    let point_pitch = Memo::new(move |_| state.point.get().map(|p| p.0));
    Effect::new(move |_| pitch.set(format!("{:.1}", point_pitch.get().unwrap_or(0.0))));
    let take = move |_| {
        state.scenario.with_untracked(|s| {
            for (f, text) in KEYS.iter().filter_map(|k| fields::find(k)).zip(values) {
                text.set(fmt_num((f.get)(s)));
            }
            tool.set(s.tool.active);
        });
        pitch.set(format!("{:.1}", point_pitch.get_untracked().unwrap_or(0.0)));
    };
    let explain = move |_| {
        if busy.get_untracked() {
            return;
        }
        let vals: Vec<String> = values.iter().map(|v| v.get_untracked()).collect();
        let case = state
            .scenario
            .with_untracked(|s| stop_case(s, &pitch.get_untracked(), &vals, tool.get_untracked()));
        let (s, p) = match case {
            Ok(c) => c,
            Err(e) => return errors.set(e),
        };
        let o = observed.get_untracked();
        let asked = format!(
            "Stopped at pitch {}°, roll {} °, current {} m/s at {} °, tool {}; observed: {}.",
            fmt_num(p),
            fmt_num(s.environment.roll_deg),
            fmt_num(s.environment.current_speed_ms),
            fmt_num(s.environment.current_angle_deg),
            if s.tool.active { "working" } else { "stowed" },
            observed_text(o)
        );
        // One strength scan per input and step: say so, and run after the next paint
        // (a callback in the frame after next: the first frame paints "working").
        busy.set(true);
        request_animation_frame(move || {
            request_animation_frame(move || {
                let t0 = io::now_ms();
                let r = explain_stop(&s, p, o);
                let ms = io::now_ms() - t0;
                match r {
                    Ok(a) => {
                        errors.set(Vec::new());
                        answer.set(Some(Arc::new(Answer { a, asked, ms })));
                    }
                    Err(e) => errors.set(e.0.into_iter().map(|e| (e.field, e.message)).collect()),
                }
                busy.set(false);
            })
        });
    };
    let input = move |id: &'static str, label: String, text: RwSignal<String>| {
        view! {
            <label for=id>{label}</label>
            <input id=id type="text" inputmode="decimal" prop:value=text on:input=move |ev| text.set(event_target_value(&ev))/>
        }
    };
    let label = |key: &str| {
        fields::find(key)
            .map(|f| format!("{} [{}]", f.label, f.unit))
            .unwrap_or_default()
    };
    view! {
        <section class="stop-panel" id="stop-box" aria-label="A stop explained">
            <h2>"A stop explained"</h2>
            <p class="stop-help no-print">"Where and how the trencher stopped, and what happened: the strengths at that pitch where the model gives the same, and which inputs move them most. The boxes follow the inputs until typed in."</p>
            <form class="stop-form no-print" on:submit=|ev: web_sys::SubmitEvent| ev.prevent_default()>
                {input("stop-pitch", "Pitch [°]".into(), pitch)}
                {input("stop-roll", label(KEYS[0]), values[0])}
                {input("stop-current", label(KEYS[1]), values[1])}
                {input("stop-angle", label(KEYS[2]), values[2])}
                <label for="stop-tool">"Tool"</label>
                <select id="stop-tool" on:change=move |ev| tool.set(event_target_value(&ev) == "working")>
                    <option value="working" prop:selected=move || tool.get()>"working"</option>
                    <option value="stowed" prop:selected=move || !tool.get()>"stowed"</option>
                </select>
                <label for="stop-observed">"What happened"</label>
                <select id="stop-observed" on:change=move |ev| {
                    if let Some(o) = Observed::parse(&event_target_value(&ev)) {
                        observed.set(o);
                    }
                }>
                    {Observed::ALL.into_iter().map(|o| view! {
                        <option value=o.as_str() prop:selected=move || observed.get() == o>{observed_text(o)}</option>
                    }).collect_view()}
                </select>
                <div class="buttons">
                    <button type="button" id="stop-take" on:click=take>"Take the current inputs"</button>
                    <button type="submit" id="stop-explain" on:click=explain prop:disabled=busy>
                        {move || if busy.get() { "Working…" } else { "Explain" }}
                    </button>
                </div>
            </form>
            <ul class="table-errors" id="stop-error" role="alert" class:hidden=move || errors.with(Vec::is_empty)>
                {move || errors.get().into_iter().map(|(f, m)| view! { <li><code>{f}</code>": "{m}</li> }).collect_view()}
            </ul>
            <div id="stop-answer" class:stale=busy>{move || answer.get().map(|a| answer_view(&a))}</div>
        </section>
    }
}
