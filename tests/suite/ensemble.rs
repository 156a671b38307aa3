//! Ensembles over plant uncertainty: perturbation specs, members and quantile bands.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::ensemble::bands::{quantile, P2, QUANTILES};
use els_playground::ensemble::perturb::{Group, Law, SpecError, SYNTAX};
use els_playground::ensemble::{
    runs_csv, BandGrid, Bands, Ensemble, EnsembleError, Perturbation, RunLine, Seeds,
};
use els_playground::sim::trace::Trace;
use els_playground::{simulate, Scenario, Scheme};
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

fn spec(text: &str) -> Perturbation {
    text.parse().unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn ensemble(base: Scenario, size: u64, specs: &[&str]) -> Ensemble {
    Ensemble::new(
        base,
        size,
        Seeds::From(1),
        7,
        specs.iter().map(|s| spec(s)).collect(),
    )
    .unwrap()
}

/// The scenario's value at a dotted path with an optional `[i]`.
fn value_at(s: &Scenario, path: &str) -> f64 {
    let tree = serde_json::to_value(s).unwrap();
    let (field, index) = match path.split_once('[') {
        Some((f, i)) => (f, Some(i.trim_end_matches(']').parse::<usize>().unwrap())),
        None => (path, None),
    };
    let v = tree.pointer(&format!("/{}", field.replace('.', "/"))).unwrap();
    match index {
        Some(i) => v[i].as_f64().unwrap(),
        None => v.as_f64().unwrap(),
    }
}

#[test]
fn perturbation_specs_parse_and_bad_ones_name_the_allowed_form() {
    let good = [
        ("plant=10%", Group::Plant, 0.1, Law::Uniform),
        ("plant=normal:10%", Group::Plant, 0.1, Law::Normal),
        ("actuator=uniform:5%", Group::Actuator, 0.05, Law::Uniform),
        ("disturbance=100%", Group::Disturbance, 1.0, Law::Uniform),
        ("plant=0.5%", Group::Plant, 0.005, Law::Uniform),
    ];
    for (text, group, level, law) in good {
        assert_eq!(spec(text), Perturbation { group, level, law }, "{text}");
    }
    let bad = [
        ("plant", "no '='"),
        ("plant=10", "needs a % sign"),
        ("plant=0%", "outside (0, 100] %"),
        ("plant=100.5%", "outside (0, 100] %"),
        ("plant=-5%", "outside (0, 100] %"),
        ("plant=NaN%", "outside (0, 100] %"),
        ("plant=ten%", "not a number"),
        ("arm=10%", "unknown group \"arm\""),
        ("plant=gauss:10%", "unknown distribution \"gauss\""),
    ];
    for (text, why) in bad {
        let e: SpecError = text.parse::<Perturbation>().unwrap_err();
        let message = e.to_string();
        assert!(message.starts_with(&format!("{text}: ")), "{message}");
        assert!(
            message.contains(why) && message.contains(SYNTAX),
            "{text}: {message}"
        );
    }
    let twice = Ensemble::new(
        Scenario::default(),
        4,
        Seeds::From(1),
        1,
        vec![spec("plant=1%"), spec("actuator=1%"), spec("plant=normal:2%")],
    );
    assert_eq!(twice.unwrap_err(), EnsembleError::Repeated("plant"));
    for size in [0, 100_001] {
        let e = Ensemble::new(Scenario::default(), size, Seeds::From(1), 1, vec![]).unwrap_err();
        assert_eq!(e, EnsembleError::Size(size));
    }
    let e = Ensemble::new(Scenario::default(), 3, Seeds::From(u64::MAX - 1), 1, vec![]).unwrap_err();
    assert!(matches!(e, EnsembleError::SeedOverflow { .. }), "{e}");
}

#[test]
fn uniform_draws_lie_within_the_level_of_nominal_and_touch_nothing_else() {
    for base in [
        Scenario::default(),
        Scenario::from_json(r#"{"plant": {"model": "vessel"}}"#).unwrap(),
    ] {
        let p = 0.3;
        let def = ensemble(
            base.clone(),
            100,
            &["plant=30%", "actuator=30%", "disturbance=30%"],
        );
        let plant_fields: Vec<&str> = base
            .fields()
            .filter(|f| f.path.starts_with("plant.") && f.kind == els_playground::scenario::FieldKind::Number)
            .map(|f| f.path)
            .collect();
        let (mut below, mut above) = (0, 0);
        for k in 0..def.size() {
            let m = def.member(k).unwrap();
            assert_eq!(m.scenario.disturbance.seed, 1 + k);
            let names: Vec<&str> = m.drawn.iter().map(|d| d.0.as_str()).collect();
            for f in &plant_fields {
                assert!(names.contains(f), "{f} is drawn: {names:?}");
            }
            for i in 0..base.dofs() {
                assert!(names.contains(&format!("actuator.tau_m[{i}]").as_str()));
                assert!(names.contains(&format!("disturbance.v[{i}]").as_str()));
            }
            assert_eq!(names.len(), plant_fields.len() + 2 * base.dofs());
            let mut tree = serde_json::to_value(&m.scenario).unwrap();
            for (path, v) in &m.drawn {
                let nominal = value_at(&base, path);
                let (lo, hi) = ((1.0 - p) * nominal, (1.0 + p) * nominal);
                assert!(
                    lo.min(hi) <= *v && *v <= lo.max(hi),
                    "{path} = {v}, nominal {nominal}"
                );
                assert_eq!(
                    value_at(&m.scenario, path),
                    *v,
                    "{path}: the member holds the drawn value"
                );
                below += usize::from(v.abs() < nominal.abs());
                above += usize::from(v.abs() > nominal.abs());
                // Put the nominal value back: the rest of the member is the base.
                let (field, index) = path.split_once('[').unwrap_or((path, ""));
                let slot = tree
                    .pointer_mut(&format!("/{}", field.replace('.', "/")))
                    .unwrap();
                match index.trim_end_matches(']').parse::<usize>() {
                    Ok(i) => slot[i] = nominal.into(),
                    Err(_) => *slot = nominal.into(),
                }
            }
            let mut expected = serde_json::to_value(&base).unwrap();
            expected["disturbance"]["seed"] = (1 + k).into();
            assert_eq!(
                tree, expected,
                "member {k} differs from the base only in its draws"
            );
        }
        assert!(
            below > 100 && above > 100,
            "draws fall on both sides: {below} {above}"
        );
    }
}

#[test]
fn a_member_drawn_alone_is_the_member_of_any_larger_ensemble() {
    let small = ensemble(Scenario::default(), 5, &["plant=normal:10%", "disturbance=20%"]);
    let large = ensemble(Scenario::default(), 500, &["plant=normal:10%", "disturbance=20%"]);
    let all: Vec<_> = (0..large.size()).map(|k| large.member(k).unwrap()).collect();
    for k in [0, 3, 4] {
        assert_eq!(small.member(k).unwrap(), all[k as usize], "member {k}");
    }
    assert_eq!(large.member(321).unwrap(), all[321]);
    assert_ne!(all[0].drawn, all[1].drawn);
    // A group's draws do not depend on which other groups are perturbed.
    let plant_only = ensemble(Scenario::default(), 5, &["plant=normal:10%"]);
    let m = plant_only.member(2).unwrap();
    assert_eq!(m.drawn[..], all[2].drawn[..m.drawn.len()]);
    assert_eq!(m.scenario.plant, all[2].scenario.plant);
    // Another draw seed, other draws; a fixed seed keeps the base's noise seed.
    let other = Ensemble::new(
        Scenario::default(),
        5,
        Seeds::Fixed,
        8,
        vec![spec("plant=normal:10%")],
    )
    .unwrap();
    let o = other.member(2).unwrap();
    assert_ne!(o.drawn, m.drawn);
    assert_eq!(o.scenario.disturbance.seed, Scenario::default().disturbance.seed);
}

#[test]
fn a_member_runs_bit_for_bit_as_the_single_run_of_its_scenario() {
    let mut base = Scenario::from_json(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 0.5}}"#).unwrap();
    base.sim.out_dt = 0.05;
    let def = ensemble(base, 3, &["plant=15%", "actuator=normal:10%"]);
    let m = def.member(2).unwrap();
    let from_json = Scenario::from_json(&m.scenario.to_json()).unwrap();
    assert_eq!(from_json, m.scenario);
    for scheme in [Scheme::Direct, Scheme::Smc] {
        let (a, b) = (
            simulate(&m.scenario, scheme).unwrap(),
            simulate(&from_json, scheme).unwrap(),
        );
        assert_eq!(a.trace.to_csv(), b.trace.to_csv());
        assert_eq!(a.metrics, b.metrics);
    }
}

#[test]
fn a_member_no_draw_of_which_is_valid_is_an_error_naming_the_field() {
    // Every arm parameter at its upper limit: a draw is valid only if all nine
    // factors are at most 1, one in 512.
    let base = Scenario::from_json(
        r#"{"plant": {"m1": 100, "m2": 100, "L1": 10, "L2": 10, "l1": 10, "l2": 10, "mu1": 100, "mu2": 100, "g": 100}}"#,
    )
    .unwrap();
    let def = ensemble(base, 10, &["plant=100%"]);
    let mut failed = 0;
    for k in 0..def.size() {
        match def.member(k) {
            Ok(m) => {
                m.scenario.validate().unwrap();
                assert!(m.drawn.iter().all(|(_, v)| *v > 0.0));
            }
            Err(e @ EnsembleError::NoValidDraw { .. }) => {
                let EnsembleError::NoValidDraw { member, last } = &e else {
                    unreachable!()
                };
                assert_eq!(*member, k);
                assert!(last.field().starts_with("plant."), "{e}");
                let message = e.to_string();
                assert!(
                    message.starts_with(&format!("member {k}: none of 100 draws")),
                    "{message}"
                );
                assert!(
                    message.contains(last.field()) && message.contains("must be"),
                    "{message}"
                );
                failed += 1;
            }
            Err(e) => panic!("{e}"),
        }
    }
    assert!(failed > 0, "some member finds no valid draw");
}

/// The bands' CSV as numbers: a row per grid point, a column per header name.
fn read_csv(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Whether row i of `trace` is present: rows 0..=i are on `grid`, their q, e1 and τ
/// finite.
fn present(trace: &Trace, grid: &[f64], i: usize) -> bool {
    (0..=i).all(|j| {
        j < trace.len()
            && j < grid.len()
            && trace.t[j] == grid[j]
            && (0..trace.dofs()).all(|d| {
                trace.q[d][j].is_finite() && trace.e1[d][j].is_finite() && trace.tau[d][j].is_finite()
            })
    })
}

#[test]
fn exact_bands_of_seven_runs_match_a_brute_force_over_their_traces() {
    // The default κ_d = 1: the direct scheme reaches the barrier within a fraction of a
    // second, each member at its own time.
    let mut base = Scenario::default();
    base.sim.t_f = 0.4;
    base.sim.dt = 1e-4;
    base.sim.out_dt = 0.001;
    let def = ensemble(base, 7, &["plant=30%", "actuator=20%"]);
    let grid = BandGrid::of(def.base());
    let traces: Vec<Trace> = (0..7)
        .map(|k| {
            simulate(&def.member(k).unwrap().scenario, Scheme::Direct)
                .unwrap()
                .trace
        })
        .collect();
    let mut bands = Bands::new(&grid, 7);
    for t in &traces {
        bands.add(&grid.take(t));
    }
    assert!(bands.is_exact());
    let (header, rows) = read_csv(&bands.to_csv());
    assert_eq!(header[..4], ["t", "n", "q1_min", "q1_p5"]);
    assert_eq!(header.len(), 2 + 6 * 7);
    let counts: Vec<usize> = rows.iter().map(|r| r[1] as usize).collect();
    assert_eq!(counts[0], 7);
    assert!(
        counts.iter().any(|&n| 0 < n && n < 7),
        "some runs stop early: {counts:?}"
    );
    assert!(counts.windows(2).all(|w| w[0] >= w[1]));
    let signal = |t: &Trace, name: &str, i: usize| -> f64 {
        t.columns().into_iter().find(|c| c.0 == name).unwrap().1[i]
    };
    let mut checked = 0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0], grid.times()[i]);
        let here: Vec<&Trace> = traces.iter().filter(|t| present(t, grid.times(), i)).collect();
        assert_eq!(here.len(), counts[i], "n at t = {}", row[0]);
        for (s, name) in header[2..]
            .chunks(7)
            .map(|c| c[0].trim_end_matches("_min"))
            .enumerate()
        {
            let mut v: Vec<f64> = here.iter().map(|t| signal(t, name, i)).collect();
            v.sort_by(f64::total_cmp);
            let n = v.len();
            let cells = &row[2 + 7 * s..2 + 7 * (s + 1)];
            assert_eq!((cells[0], cells[6]), (v[0], v[n - 1]), "{name} min, max");
            for (c, p) in cells[1..6].iter().zip(QUANTILES) {
                // Linear between the order statistics at (n - 1)p.
                let h = (n - 1) as f64 * p;
                let (lo, hi) = (h.floor() as usize, (h.ceil() as usize).min(n - 1));
                let expected = v[lo] + (h - lo as f64) * (v[hi] - v[lo]);
                assert!(
                    (c - expected).abs() <= 1e-12 * expected.abs().max(1e-300),
                    "{name} p{p}"
                );
                if n == 7 && p == 0.5 {
                    assert_eq!(*c, v[3]);
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 6 * 100);
}

#[test]
fn bands_drop_a_run_at_its_first_row_off_the_grid_or_not_finite() {
    let mut s = Scenario::default();
    s.sim.t_f = 0.03;
    s.sim.dt = 0.01;
    s.sim.out_dt = 0.01;
    let grid = BandGrid::of(&s);
    let g = grid.times().to_vec();
    assert_eq!(g.len(), 4);
    let trace = |t: &[f64], q: &[f64]| {
        let mut tr = Trace::with_capacity(t.len(), 2);
        tr.t = t.to_vec();
        for d in 0..2 {
            tr.q[d] = q.to_vec();
            tr.e1[d] = vec![0.0; t.len()];
            tr.tau[d] = vec![1.0; t.len()];
        }
        tr
    };
    let runs = [
        trace(&g, &[1.0, 2.0, 3.0, 4.0]),
        // Stopped: its last row is the stop state, off the grid.
        trace(&[g[0], g[1], 0.015], &[5.0, 6.0, 7.0]),
        // Diverged at the third point.
        trace(&g, &[9.0, 10.0, f64::NAN, 12.0]),
    ];
    let mut bands = Bands::new(&grid, 3);
    for r in &runs {
        bands.add(&grid.take(r));
    }
    let (header, rows) = read_csv(&bands.to_csv());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let column = |name: &str| rows.iter().map(|r| r[col(name)]).collect::<Vec<f64>>();
    assert_eq!(column("n"), [3.0, 3.0, 1.0, 1.0]);
    assert_eq!(column("q1_min"), [1.0, 2.0, 3.0, 4.0]);
    assert_eq!(column("q2_max"), [9.0, 10.0, 3.0, 4.0]);
    assert_eq!(column("q1_p50"), [5.0, 6.0, 3.0, 4.0]);
    assert_eq!(column("q1_p25"), [3.0, 4.0, 3.0, 4.0]);
    assert_eq!(column("tau2_p95"), [1.0; 4]);
    // No run present: no row.
    let mut empty = Bands::new(&grid, 3);
    empty.add(&grid.take(&trace(&[0.5], &[0.0])));
    assert_eq!(empty.to_csv().lines().count(), 1);
}

#[test]
fn the_band_grid_is_the_time_column_of_a_run_to_the_horizon() {
    let configs = [
        (r#"{"sim": {"t_f": 0.5, "out_dt": 0.01}}"#, Scheme::Damwooc),
        (
            r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 0.37, "dt": 0.001, "out_dt": 0.02, "integrator": "auto"}}"#,
            Scheme::Smc,
        ),
        (
            r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 0.37, "dt": 0.001, "out_dt": 0.02, "integrator": "auto"}}"#,
            Scheme::Direct,
        ),
        (
            r#"{"sim": {"t_f": 0.5, "dt": 0.001, "out_dt": 0.03}, "digital": {"ts": 0.0005}}"#,
            Scheme::Damwooc,
        ),
        (
            r#"{"sim": {"t_f": 0.5, "dt": 0.0001, "out_dt": 0.01}, "digital": {"ts": 0.002}}"#,
            Scheme::Iamwooc,
        ),
    ];
    for (json, scheme) in configs {
        let s = Scenario::from_json(json).unwrap();
        let run = simulate(&s, scheme).unwrap();
        assert_eq!(run.status, els_playground::Status::Ok, "{json}");
        assert_eq!(BandGrid::of(&s).times(), run.trace.t, "{json}");
    }
}

/// A distribution, as a function of two uniforms on [0, 1).
type Shape = fn(f64, f64) -> f64;

/// Deterministic samples for the streaming estimate.
fn samples(n: usize, seed: u64, shape: Shape) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (0..n).map(|_| shape(unit(), unit())).collect()
}

#[test]
fn p2_estimates_stay_within_two_percent_in_rank_and_are_exact_below_five_values() {
    let shapes: [(&str, Shape); 3] = [
        ("uniform", |u, _| u),
        ("normal", |u, v| {
            (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }),
        ("exponential", |u, _| -(1.0 - u).ln()),
    ];
    for (name, shape) in shapes {
        let x = samples(2000, 3, shape);
        let mut sorted = x.clone();
        sorted.sort_by(f64::total_cmp);
        for p in QUANTILES {
            let mut est = P2::new(p);
            x.iter().for_each(|&v| est.add(v));
            let rank = sorted.iter().filter(|&&v| v <= est.value()).count() as f64 / 2000.0;
            assert!(
                (rank - p).abs() < 0.02,
                "{name} p{p}: the estimate's rank is {rank}"
            );
            assert_eq!(est.range(), Some((sorted[0], sorted[1999])));
        }
    }
    for n in 1..5 {
        let x = samples(n, 4, |u, _| u);
        let mut sorted = x.clone();
        sorted.sort_by(f64::total_cmp);
        for p in QUANTILES {
            let mut est = P2::new(p);
            x.iter().for_each(|&v| est.add(v));
            assert_eq!(est.value(), quantile(&sorted, p));
        }
    }
    assert!(P2::new(0.5).value().is_nan() && P2::new(0.5).range().is_none());
}

#[test]
fn bands_of_more_than_two_hundred_runs_are_p2_estimates_in_the_same_columns() {
    let mut s = Scenario::default();
    s.sim.t_f = 0.01;
    s.sim.dt = 0.01;
    s.sim.out_dt = 0.01;
    let grid = BandGrid::of(&s);
    let x = samples(1000, 5, |u, _| u);
    let mut exact = Bands::new(&grid, 200);
    let mut streaming = Bands::new(&grid, 1000);
    assert!(exact.is_exact() && !streaming.is_exact());
    for (k, &v) in x.iter().enumerate() {
        let mut tr = Trace::with_capacity(2, 2);
        tr.t = vec![0.0, 0.01];
        for d in 0..2 {
            tr.q[d] = vec![v, 2.0 * v];
            tr.e1[d] = vec![-v, 0.0];
            tr.tau[d] = vec![v * v, 1.0];
        }
        if k < 200 {
            exact.add(&grid.take(&tr));
        }
        streaming.add(&grid.take(&tr));
    }
    let (h1, _) = read_csv(&exact.to_csv());
    let (h2, rows) = read_csv(&streaming.to_csv());
    assert_eq!(h1, h2);
    assert_eq!(rows[0][1], 1000.0);
    let col = |name: &str| h2.iter().position(|h| h == name).unwrap();
    for name in ["q1", "q2"] {
        for (suffix, p) in ["p5", "p25", "p50", "p75", "p95"].iter().zip(QUANTILES) {
            let est = rows[0][col(&format!("{name}_{suffix}"))];
            assert!((est - p).abs() < 0.03, "{name}_{suffix} = {est}");
        }
    }
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(rows[0][col("q1_min")], min);
    assert_eq!(rows[0][col("e1_1_max")], -min);
}

/// FNV-1a, 64 bits, as golden.rs digests its texts.
fn digest(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `els ensemble --config scenarios/kappa-c.json --tf 2 --seeds 4 --perturb
/// plant=20% --scheme direct`, member by member: its runs.csv and
/// bands-direct.csv.
fn kappa_c_plant20_direct() -> (String, String) {
    let mut base = Scenario::from_json(include_str!("../../scenarios/kappa-c.json")).unwrap();
    base.sim.t_f = 2.0;
    // The CLI's defaults: --first-seed 1, --draw-seed 1.
    let def = Ensemble::new(base, 4, Seeds::From(1), 1, vec![spec("plant=20%")]).unwrap();
    let grid = BandGrid::of(def.base());
    let mut bands = Bands::new(&grid, def.size());
    let mut lines = Vec::new();
    for k in 0..def.size() {
        let member = def.member(k).unwrap();
        let run = simulate(&member.scenario, Scheme::Direct).unwrap();
        lines.push(RunLine::of(&run, &member));
        bands.add(&grid.take(&run.trace));
    }
    (runs_csv(&lines), bands.to_csv())
}

/// The same digests natively and in WASM (wasm-pack test --node): the drawn
/// plants, the noise, the runs, their metrics and the bands, to the last bit.
#[test]
fn a_perturbed_ensemble_is_the_same_bytes_natively_and_in_wasm() {
    let (runs, bands) = kappa_c_plant20_direct();
    assert_eq!(runs.lines().count(), 1 + 4);
    assert_eq!(
        (digest(&runs), digest(&bands)),
        (0x00622e93cd837d11, 0xdbfd89617d86cc98),
        "runs.csv:\n{runs}"
    );
}

/// And the CLI, which maps the members over every core, writes those bytes.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_cli_writes_the_same_ensemble() {
    let dir = std::env::temp_dir().join(format!("els-ensemble-digest-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_els"))
        .args([
            "ensemble",
            "--config",
            "scenarios/kappa-c.json",
            "--tf",
            "2",
            "--seeds",
            "4",
            "--perturb",
            "plant=20%",
            "--scheme",
            "direct",
            "--out",
            dir.to_str().unwrap(),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (runs, bands) = kappa_c_plant20_direct();
    assert_eq!(std::fs::read_to_string(dir.join("runs.csv")).unwrap(), runs);
    assert_eq!(
        std::fs::read_to_string(dir.join("bands-direct.csv")).unwrap(),
        bands
    );
}
