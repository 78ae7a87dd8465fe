//! Set-ups compared along the route (issue 17 item 2, [`crate::route::compare`]): up to four
//! set-ups, each named and each the inputs on screen with its own changes (`KEY=VALUE` lines,
//! the keys of `--set`), so that a slider moves every set-up alike. The Route view assesses
//! each, draws one risk lane per set-up and shows the summary table here.

use crate::app::route_view::{lane_scenarios, RouteState, SetupDraft};
use crate::route::chart::{css_color, station_at, verdict_color};
use crate::route::compare::{worst_text, Comparison, EXAMPLE_SETUPS, MAX_SETUPS};
use crate::route::Verdict;
use leptos::prelude::*;

/// Each set-up's verdict at a KP: "13 cm grousers mobile · flat tracks sinking".
pub fn verdicts_at(c: &Comparison, kp: f64) -> String {
    c.lanes
        .iter()
        .filter_map(|l| {
            let st = &l.assessment.stations;
            station_at(st, kp)
                .and_then(|i| st.get(i))
                .map(|s| format!("{} {}", l.name, s.verdict.label()))
        })
        .collect::<Vec<_>>()
        .join(" · ")
}

/// The summary table: per set-up the km mobile and at risk per mode, the worst stretch.
pub fn comparison_table(c: &Comparison) -> impl IntoView {
    let swatch = |v: Verdict| format!("background:{}", css_color(verdict_color(v)));
    let rows = c
        .rows
        .iter()
        .map(|r| {
            view! {
                <tr data-setup=r.name.clone()>
                    <th scope="row" title=r.scenario.clone()>{r.name.clone()}</th>
                    <td data-col="mobile">{format!("{:.2}", r.mobile_km)}</td>
                    <td data-col="sinking">{format!("{:.2}", r.sinking_km)}</td>
                    <td data-col="digging_in">{format!("{:.2}", r.digging_in_km)}</td>
                    <td data-col="on_ice">{format!("{:.2}", r.on_ice_km)}</td>
                    <td data-col="tipping">{format!("{:.2}", r.tipping_km)}</td>
                    <td data-col="worst">{worst_text(&r.worst)}</td>
                </tr>
            }
        })
        .collect_view();
    let head = |v: Verdict, text: &'static str| {
        view! { <th scope="col"><span class="swatch" style=swatch(v) aria-hidden="true"></span>{text}</th> }
    };
    view! {
        <table class="setup-summary" id="setup-summary">
            <caption>"Set-ups compared along the route, at the interpreted strength [km]"</caption>
            <thead>
                <tr>
                    <th scope="col">"set-up"</th>
                    {head(Verdict::Mobile, "mobile")}
                    {head(Verdict::Sinking, "sinking")}
                    {head(Verdict::DiggingIn, "digging in")}
                    {head(Verdict::SlippingOnSurface, "on ice")}
                    {head(Verdict::Tipping, "tipping")}
                    <th scope="col">"worst stretch"</th>
                </tr>
            </thead>
            <tbody>{rows}</tbody>
        </table>
    }
}

/// The set-ups box: the drafts, their errors, compare and stop.
#[component]
pub fn SetupsBox(rs: RouteState, state: crate::app::AppState) -> impl IntoView {
    let drafts = RwSignal::new(vec![
        SetupDraft {
            name: "as on screen".into(),
            changes: String::new(),
        },
        SetupDraft {
            name: "flat tracks".into(),
            changes: "flat_track=true".into(),
        },
    ]);
    let error = RwSignal::new(None::<String>);
    let apply = move |_| {
        let list = drafts.get_untracked();
        let checked = state.scenario.with_untracked(|s| lane_scenarios(s, &list).map(|_| ()));
        match checked {
            Ok(()) => {
                error.set(None);
                rs.setups.set(list);
            }
            Err(e) => error.set(Some(format!("Not compared: {e}. The chart keeps what it shows."))),
        }
    };
    let example = move |_| {
        drafts.set(
            EXAMPLE_SETUPS
                .iter()
                .map(|(n, c)| SetupDraft {
                    name: n.to_string(),
                    changes: c.to_string(),
                })
                .collect(),
        )
    };
    let add = move |_| {
        drafts.update(|d| {
            if d.len() < MAX_SETUPS {
                let n = d.len() + 1;
                d.push(SetupDraft {
                    name: format!("set-up {n}"),
                    changes: String::new(),
                });
            }
        })
    };
    let rows = move || {
        (0..drafts.with(Vec::len))
            .map(|i| {
                let get = move |f: fn(&SetupDraft) -> String| drafts.with(|d| d.get(i).map(f).unwrap_or_default());
                view! {
                    <li class="setup-draft">
                        <input type="text" class="setup-name" maxlength="40" aria-label=format!("Name of set-up {}", i + 1)
                            prop:value=move || get(|d| d.name.clone())
                            on:change=move |ev| {
                                let v = event_target_value(&ev);
                                drafts.update(|d| if let Some(x) = d.get_mut(i) { x.name = v });
                            }/>
                        <textarea class="setup-changes" rows="2" spellcheck="false"
                            aria-label=format!("Changes of set-up {}, one KEY=VALUE per line", i + 1)
                            placeholder="e.g. grouser_length_m=0.05"
                            prop:value=move || get(|d| d.changes.clone())
                            on:change=move |ev| {
                                let v = event_target_value(&ev);
                                drafts.update(|d| if let Some(x) = d.get_mut(i) { x.changes = v });
                            }></textarea>
                        <button class="setup-remove" aria-label=format!("Remove set-up {}", i + 1)
                            on:click=move |_| drafts.update(|d| if i < d.len() { d.remove(i); })>"×"</button>
                    </li>
                }
            })
            .collect_view()
    };
    let comparing = move || rs.setups.with(|s| !s.is_empty());
    view! {
        <details class="setups-box" id="setups-box">
            <summary>"Compare set-ups along the route (up to 4)"</summary>
            <p class="setups-help">
                "Each set-up is the inputs on screen with its own changes, one "<code>"KEY=VALUE"</code>
                " per line (the keys of "<code>"--set"</code>", e.g. "<code>"grouser_length_m=0.05"</code>", "
                <code>"flat_track=true"</code>", "<code>"trench_depth_m=1.3"</code>
                "). The sliders move every set-up alike; the strip chart shows one risk lane per set-up, "
                "the readout and the explained station are the first's."
            </p>
            <ul class="setup-drafts" id="setup-drafts">{rows}</ul>
            <div class="setups-buttons">
                <button id="setup-add" disabled=move || drafts.with(|d| d.len() >= MAX_SETUPS) on:click=add>"Add set-up"</button>
                <button id="setup-example" on:click=example>"Example set-ups"</button>
                <button id="setup-compare" on:click=apply>"Compare"</button>
                <button id="setup-stop" disabled=move || !comparing() on:click=move |_| rs.setups.set(Vec::new())>"Stop comparing"</button>
            </div>
            {move || error.get().map(|e| view! { <p class="setups-error" id="setups-error" role="alert">{e}</p> })}
        </details>
    }
}
