//! The thesis's figures beside the chart, with the pinned baseline, now and difference. The
//! table is built once per row count and column set; each cell is a text node written only
//! when its text changes (one slider step rewrites only the figures that moved). A further
//! column (e.g. the thesis's own figures) is one more optional field of the row.

use crate::app::AppState;
use crate::report::{figure_rows, FigureRow};
use leptos::prelude::*;

#[component]
pub fn Figures(state: AppState) -> impl IntoView {
    let rows = Memo::new(move |_| {
        let now = state.envelope.get();
        let base = state.baseline.get();
        now.map(|now| figure_rows(&now, base.as_deref())).unwrap_or_default()
    });
    let pinned = move || state.baseline.with(|b| b.is_some());
    // The thesis's own figures when the scenario is one of its cases (thesis_cases).
    let thesis = crate::app::thesis_cases::column(state);
    let is_thesis = move || thesis.with(|t| t.is_some());
    let thesis_cell = move |i: usize| move || thesis.with(|t| t.as_ref().and_then(|t| t.get(i).cloned().flatten()));
    let count = Memo::new(move |_| rows.with(|r| r.len()));
    let text = move |i: usize, f: fn(&FigureRow) -> Option<String>| {
        move || rows.with(|r| r.get(i).and_then(f).unwrap_or_default())
    };
    view! {
        <section class="figures" aria-label="Figures">
            <div class="figures-head">
                <h2>"Figures"</h2>
                <button id="pin" class="no-print" on:click=move |_| state.baseline.set(state.envelope.get_untracked())>"Pin as baseline"</button>
                <button id="unpin" class="no-print" disabled=move || !pinned() on:click=move |_| state.baseline.set(None)>"Clear pin"</button>
            </div>
            <table id="figures">
                <thead>
                    <tr>
                        <th scope="col">"Figure (Tables 7.2, 7.14)"</th>
                        <Show when=pinned><th scope="col">"Baseline"</th></Show>
                        <th scope="col">"Now"</th>
                        <Show when=is_thesis><th scope="col" id="thesis-col">"Thesis"</th></Show>
                        <Show when=pinned><th scope="col">"Difference"</th></Show>
                    </tr>
                </thead>
                <tbody>
                    {move || (0..count.get()).map(|i| view! {
                        <tr>
                            <th scope="row">{text(i, |r| Some(r.label.clone()))}</th>
                            <Show when=pinned><td class="num">{text(i, |r| r.baseline.clone())}</td></Show>
                            <td class="num now">{text(i, |r| Some(r.now.clone()))}</td>
                            <Show when=is_thesis>
                                <td class="num thesis" class:outside-aim=move || thesis_cell(i)().is_some_and(|c| !c.within_aim)
                                    title="The thesis's value (chapter 7); marked where the model is outside the aim">
                                    {move || thesis_cell(i)().map(|c| c.text).unwrap_or_default()}
                                </td>
                            </Show>
                            <Show when=pinned><td class="num diff">{text(i, |r| r.difference.clone())}</td></Show>
                        </tr>
                    }).collect_view()}
                </tbody>
            </table>
        </section>
    }
}
