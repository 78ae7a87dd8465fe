//! "How this works": what each curve means physically, where it comes from in the thesis, and
//! what each input changes.

use leptos::prelude::*;

#[component]
pub fn Teach() -> impl IntoView {
    view! {
        <details class="teach" id="teach">
            <summary>"How this works"</summary>
            <div class="teach-body">
                <p>
                    "For every pitch (slope along the driving direction, uphill positive) the model asks two questions of the soil, "
                    "per track, and the weaker track decides (thesis Holzhaus 2021, ch. 4–6, Fig. 6.1):"
                </p>
                <dl>
                    <dt><span class="swatch vertical"></span>"Yellow, the vertical lower limit: sinking below it"</dt>
                    <dd>
                        "Can the seabed carry the track? Meyerhof's bearing capacity q_b = c·Nc·Sc + ½·γ'·B'·Nγ·Sγ (eq. 2.37–2.40, 4.19) on the "
                        "effective area L'·B' (eq. 4.17/4.18): the load's eccentricity shortens the area that carries it. Below this "
                        "strength the trencher sinks (§4.2)."
                    </dd>
                    <dt><span class="swatch lower"></span>"Blue, a horizontal limit: digging in beyond it"</dt>
                    <dd>
                        "Can the tracks push the trencher? Each track element's grouser sinks in (eq. 4.20); fully in, the soil between "
                        "grousers shears as a block (mode 1, eq. 5.10–5.13, 5.34), partly in as a passive wedge (mode 3, eq. 5.22–5.24, "
                        "5.35/5.36). Weak soil shears too easily: the tracks turn, the trencher digs itself in (ch. 5). A horizontal limit is blue "
                        "where most of the weaker track's grousers are in the soil just beyond it."
                    </dd>
                    <dt><span class="swatch upper"></span>"Green, a horizontal limit: slipping on the surface (on ice) beyond it"</dt>
                    <dd>
                        "Strong soil stops the grousers going in at all (mode 4, eq. 5.27/5.28, 5.37): only the grouser's bottom rubs on "
                        "the seabed, by friction in sand and adhesion α·Su in clay, and adhesion fades in stiff clay — the trencher is \"on ice\". "
                        "Uphill the load moves back and the front grousers leave the soil, so the lower horizontal limit can be green too: "
                        "each stretch of a limit is coloured by what the model finds just beyond it."
                    </dd>
                </dl>
                <p>
                    "The force the tracks must deliver is the tool force, any extra force, the current along the track, the weight's "
                    "slope component W·sin(pitch) and the compaction and bulldozing resistances (eq. 4.5–4.9, 5.38). Downhill it "
                    "turns negative: the tracks must brake, which is why there is a minimum pitch. Shaded: where both checks hold."
                </p>
                <h3>"What the inputs change"</h3>
                <ul>
                    <li>"Current speed and angle: drag 0.5·ρ·Cd·A·u² (eq. 4.3/4.4); head-on it adds to the required force, from the side it loads one track."</li>
                    <li>"Roll: moves load to the lower track (eq. 4.13) and across it (eq. 4.18): that track sinks first."</li>
                    <li>"Sensitivity, residual element, residual displacement, slip ratio (clay): from the residual element on (eq. 2.10) the soil is remoulded to Su/S_t (eq. 2.6, 5.30, 5.32)."</li>
                    <li>"Grouser length: the pressure under a grouser, F/(L_grouser·B), and so how deep it goes; grouser height: when it is fully in (mode 1) and the slip sinkage (eq. 4.8)."</li>
                    <li>"Flat track: no grousers, only track–soil friction or adhesion (§5.1/5.2). Tool off: no tool forces (placement, resting)."</li>
                    <li>"Grain sizes, void ratios and progress speed (sand): dilatancy and contractancy change the pore pressure on the shear planes (eq. 2.18, 2.19, 5.14–5.21)."</li>
                </ul>
                <p>"Every input has its unit and allowed range beside it; the full list is under \"All inputs\". The figures are those the thesis reports for each case (Tables 7.2, 7.14)."</p>
            </div>
        </details>
    }
}
