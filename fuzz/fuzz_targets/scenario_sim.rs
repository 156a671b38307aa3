//! Fuzz target: any bytes → JSON → Scenario → a short simulation of every scheme.
//! Nothing may panic; a valid scenario must give finite traces or a clean stop.
#![no_main]

use els_playground::{simulate, Scenario, Scheme};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(mut scenario) = Scenario::from_json(text) else { return };
    // Keep each case short: at most 200 steps of whatever dt the input chose.
    scenario.sim.t_f = scenario.sim.t_f.min(200.0 * scenario.sim.dt);
    scenario.sim.t_f = (scenario.sim.t_f / scenario.sim.dt).round().max(1.0) * scenario.sim.dt;
    scenario.sim.out_dt = scenario.sim.dt;
    if scenario.validate().is_err() {
        return;
    }
    for scheme in Scheme::ALL {
        if let Ok(run) = simulate(&scenario, scheme) {
            for (name, column) in run.trace.columns() {
                assert!(column.iter().all(|v| v.is_finite()), "{scheme}: non-finite {name}");
            }
        }
    }
});
