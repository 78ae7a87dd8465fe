//! "How this works": what each curve means physically, where it comes from in the thesis, and
//! what each input changes.

use leptos::prelude::*;

/// The text, static HTML (`teach.html`): one string costs the wasm far less than the same
/// elements built as views (issue 19 item 4).
const TEACH_HTML: &str = include_str!("teach.html");

#[component]
pub fn Teach() -> impl IntoView {
    view! { <details class="teach" id="teach" inner_html=TEACH_HTML></details> }
}
