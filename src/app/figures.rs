//! The thesis's figures beside the chart, with the pinned baseline, now and difference.

use crate::app::AppState;
use crate::report::figure_rows;
use leptos::prelude::*;

#[component]
pub fn Figures(state: AppState) -> impl IntoView {
    let rows = move || {
        let now = state.envelope.get()?;
        let base = state.baseline.get();
        Some(figure_rows(&now, base.as_deref()))
    };
    let pinned = move || state.baseline.with(|b| b.is_some());
    view! {
        <section class="figures" aria-label="Figures">
            <div class="figures-head">
                <h2>"Figures"</h2>
                <button id="pin" on:click=move |_| state.baseline.set(state.envelope.get_untracked())>"Pin as baseline"</button>
                <button id="unpin" disabled=move || !pinned() on:click=move |_| state.baseline.set(None)>"Clear pin"</button>
            </div>
            <table id="figures">
                <thead>
                    <tr>
                        <th scope="col">"Figure (Tables 7.2, 7.14)"</th>
                        <Show when=pinned><th scope="col">"Baseline"</th></Show>
                        <th scope="col">"Now"</th>
                        <Show when=pinned><th scope="col">"Difference"</th></Show>
                    </tr>
                </thead>
                <tbody>
                    {move || rows().unwrap_or_default().into_iter().map(|r| view! {
                        <tr>
                            <th scope="row">{r.label}</th>
                            {r.baseline.map(|b| view! { <td class="num">{b}</td> })}
                            <td class="num now">{r.now}</td>
                            {r.difference.map(|d| view! { <td class="num diff">{d}</td> })}
                        </tr>
                    }).collect_view()}
                </tbody>
            </table>
        </section>
    }
}
