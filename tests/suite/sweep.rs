//! Parameter maps: axis specs, metrics, cells that are single runs, grid lines.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::sweep::{Axis, AxisKind, Metric, NotAllowed, PerDof, Refusal, Sweep, SweepError};
use els_playground::{simulate, Scenario, Scheme};

fn base() -> Scenario {
    let mut s = Scenario::from_json(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"dt": 0.001}}"#).unwrap();
    s.sim.t_f = 0.3;
    s
}

fn axis(spec: &str) -> Axis {
    Axis::parse(spec, &base()).unwrap_or_else(|e| panic!("{spec}: {e}"))
}

#[test]
fn axes_space_their_points_evenly_or_geometrically_with_exact_ends() {
    let a = axis("actuator.tau_m[0]=5:40:8");
    assert_eq!((a.field.path, a.index, a.log), ("actuator.tau_m", Some(0), false));
    assert_eq!(a.values, [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]);
    let b = axis("task.delta=0.01:1:3:log");
    assert_eq!((b.index, b.log), (None, true));
    assert_eq!(b.values[0], 0.01);
    assert!((b.values[1] - 0.1).abs() < 1e-15);
    assert_eq!(b.values[2], 1.0);
    assert_eq!(axis("plant.m1=0.1:2:256").values.len(), 256);
}

#[test]
fn bad_axes_say_why() {
    for (spec, why) in [
        ("task.q0", "no '='"),
        ("task.q9=0:1:3", "unknown field \"task.q9\""),
        ("sim.integrator=0:1:3", "is not a numeric field"),
        ("sim.dt[0]=0.001:0.01:3", "sim.dt has no elements"),
        ("task.q0[2]=0:1:3", "elements 0 to 1"),
        ("task.q0[x]=0:1:3", "write an element as PATH[i]"),
        ("task.q0=0:1", "is not FROM:TO:N"),
        ("task.q0=0:1:3:lin", "is not FROM:TO:N"),
        ("task.q0=0:1:1", "N = 1 must be a whole number from 2 to 256"),
        ("task.q0=0:1:257", "N = 257"),
        ("task.q0=1:0:3", "FROM = 1 must be below TO = 0"),
        ("task.q0=a:1:3", "\"a\" is not a finite number"),
        ("task.q0=-1:1:3:log", "log spacing needs FROM > 0"),
        (
            "task.q0=0:4:3",
            "task.q0 = 4 is outside its range: must be ≥ -3.2 and ≤ 3.2 rad",
        ),
        (
            "task.delta=0:1:3",
            "task.delta = 0 is outside its range: must be > 0",
        ),
    ] {
        let e = Axis::parse(spec, &base()).unwrap_err();
        assert!(e.contains(why), "{spec}: {e}");
    }
    let twice = Sweep::new(
        base(),
        vec![axis("task.q0=0:1:3"), axis("task.q0[1]=0:1:3")],
        Metric::Status,
        1,
    );
    assert!(
        matches!(twice, Err(SweepError::Axes(e)) if e.contains("task.q0 and task.q0[1] set the same value"))
    );
    let apart = Sweep::new(
        base(),
        vec![axis("task.q0[0]=0:1:3"), axis("task.q0[1]=0:1:3")],
        Metric::Status,
        1,
    );
    assert!(apart.is_ok());
    let seeds = Sweep::new(base(), vec![axis("task.q0=0:1:3")], Metric::Status, 0);
    assert!(matches!(seeds, Err(SweepError::Seeds(_))));
}

#[test]
fn metrics_name_all_dofs_or_one() {
    let cases = [
        ("status", Metric::Status),
        ("stop_time", Metric::StopTime),
        ("iae", Metric::PerDof(PerDof::Iae, None)),
        ("iae2", Metric::PerDof(PerDof::Iae, Some(1))),
        ("max_e1", Metric::PerDof(PerDof::MaxE1, None)),
        ("max_e1_1", Metric::PerDof(PerDof::MaxE1, Some(0))),
        ("margin1", Metric::PerDof(PerDof::Margin, Some(0))),
        ("chattering", Metric::PerDof(PerDof::Chattering, None)),
    ];
    for (name, metric) in cases {
        assert_eq!(Metric::parse(name, 2), Ok(metric), "{name}");
        assert_eq!(metric.name(), name);
    }
    assert!(Metric::parse("iae3", 2)
        .unwrap_err()
        .contains("degrees of freedom 1 to 2"));
    assert!(Metric::parse("settling", 2)
        .unwrap_err()
        .contains("unknown metric"));
    let run = simulate(&base(), Scheme::Damwooc).unwrap();
    let m = &run.metrics;
    assert_eq!(Metric::parse("iae", 2).unwrap().of(&run), m.iae[0] + m.iae[1]);
    assert_eq!(
        Metric::parse("max_e1", 2).unwrap().of(&run),
        m.max_abs_e[0].max(m.max_abs_e[1])
    );
    assert_eq!(
        Metric::parse("margin", 2).unwrap().of(&run),
        m.margin[0].min(m.margin[1])
    );
    assert_eq!(Metric::Status.of(&run), 1.0);
}

#[test]
fn a_cell_is_the_single_run_of_the_scenario_with_those_values_to_the_bit() {
    let sweep = Sweep::new(
        base(),
        vec![axis("actuator.tau_m[1]=2:20:4:log"), axis("task.delta=0.1:0.7:3")],
        Metric::PerDof(PerDof::Iae, None),
        1,
    )
    .unwrap();
    assert_eq!(sweep.len(), 12);
    let c = 7; // the first axis varies slowest: point (2, 1)
    let point = sweep.point(c);
    assert_eq!(point, [sweep.axes[0].values[2], sweep.axes[1].values[1]]);
    // As a user writes it in a config file.
    let json = format!(
        r#"{{"task": {{"kappa_d": [0, 0], "delta": [{d}, {d}]}}, "actuator": {{"tau_m": [{t0}, {t1}]}}, "sim": {{"dt": 0.001, "t_f": 0.3}}}}"#,
        d = point[1],
        t0 = base().actuator.tau_m[0],
        t1 = point[0],
    );
    let by_hand = Scenario::from_json(&json).unwrap();
    let cell = sweep.scenario(c).unwrap();
    assert_eq!(cell, by_hand);
    let (a, b) = (
        simulate(&cell, Scheme::Damwooc).unwrap(),
        simulate(&by_hand, Scheme::Damwooc).unwrap(),
    );
    assert_eq!(a.metrics, b.metrics);
    assert_eq!(a.trace.to_csv(), b.trace.to_csv());
    let line = sweep.line(&sweep.cell(c, &[sweep.outcome(&a)]));
    let iae = a.metrics.iae[0] + a.metrics.iae[1];
    assert_eq!(line, format!("{},{},1,0.3,{iae}\n", point[0], point[1]));
    assert_eq!(
        sweep.parse_line(line.trim_end()),
        Some(sweep.cell(c, &[sweep.outcome(&a)]))
    );
    assert_eq!(sweep.header(), "actuator.tau_m[1],task.delta,ran,t_end,iae\n");
}

#[test]
fn seeds_of_a_cell_follow_its_noise_seed_and_reduce_to_a_share_and_medians() {
    let sweep = Sweep::new(base(), vec![axis("task.q0[1]=0.9:1.1:2")], Metric::Status, 3).unwrap();
    let cell = sweep.scenario(1).unwrap();
    let seeds: Vec<u64> = (0..3).map(|k| sweep.seeded(&cell, k).disturbance.seed).collect();
    let s0 = base().disturbance.seed;
    assert_eq!(seeds, [s0, s0 + 1, s0 + 2]);
    let outcome = |ran, t_end| els_playground::sweep::Outcome {
        ran,
        t_end,
        metric: 0.0,
    };
    let c = sweep.cell(1, &[outcome(true, 0.3), outcome(false, 0.1), outcome(false, 0.2)]);
    assert_eq!((c.ran, c.t_end, c.metric), (1.0 / 3.0, 0.2, 1.0 / 3.0));
    assert_eq!(sweep.header(), "task.q0[1],ran,t_end\n");
}

#[test]
fn cells_a_constrained_scheme_may_not_start_from_are_kept_as_not_allowed() {
    // κ_d = 0, so κ = κ_c; e1(0) = q0 - q_d(0) = [0.2, 0.1].
    let sweep = Sweep::new(
        base(),
        vec![axis("task.kappa_c=0.1:0.3:3"), axis("task.delta=0.1:0.7:2")],
        Metric::PerDof(PerDof::Iae, None),
        1,
    )
    .unwrap();
    for c in 0..sweep.len() {
        let outside = sweep.point(c)[0] <= 0.2;
        // The scenario itself is valid; only the constrained laws refuse it.
        assert!(sweep.scenario(c).is_ok());
        assert!(sweep.check(c, Scheme::Damwooc).is_ok());
        assert!(sweep.check(c, Scheme::Smc).is_ok());
        for scheme in [Scheme::Direct, Scheme::Indirect] {
            match sweep.check(c, scheme) {
                Ok(s) => {
                    assert!(!outside, "cell {c}");
                    assert_eq!(s, sweep.scenario(c).unwrap());
                }
                Err(Refusal { why, error }) => {
                    assert!(outside, "cell {c}");
                    assert_eq!(why, NotAllowed::InitialError);
                    assert_eq!(error.field(), "task.q0[0]");
                    let message = error.to_string();
                    assert!(
                        message.contains("must be < κ = κ_c - κ_d") && message.contains(scheme.name()),
                        "{message}"
                    );
                }
            }
        }
    }
    let refused = sweep.refused(0, NotAllowed::InitialError);
    assert_eq!(refused.values, sweep.point(0));
    assert!(!refused.is_allowed());
    assert!(refused.ran.is_nan() && refused.t_end.is_nan() && refused.metric.is_nan());
    // The header and an allowed cell's line keep their columns; a refused cell's
    // line has its values and empty fields, and reads back to the bit.
    assert_eq!(sweep.header(), "task.kappa_c,task.delta,ran,t_end,iae\n");
    assert_eq!(sweep.line(&refused), "0.1,0.1,,,\n");
    assert_eq!(sweep.parse_line("0.1,0.1,,,"), Some(refused.clone()));
    assert_eq!(refused, refused.clone(), "NaN fields compare equal to the bit");
    let ran = sweep.cell(
        5,
        &[els_playground::sweep::Outcome {
            ran: true,
            t_end: 0.3,
            metric: 0.125,
        }],
    );
    assert!(ran.is_allowed());
    assert_eq!(sweep.line(&ran), "0.3,0.7,1,0.3,0.125\n");
    assert_eq!(sweep.parse_line("0.3,0.7,1,0.3,0.125"), Some(ran));
    for bad in [
        "0.1,0.1,,",
        "0.1,0.1,1,,",
        "0.1,0.1,,0.3,",
        "x,0.1,,,",
        "0.1,0.1,,,,",
    ] {
        assert_eq!(sweep.parse_line(bad), None, "{bad}");
    }
}

#[test]
fn cells_whose_scenario_is_invalid_are_not_allowed_for_every_scheme() {
    // The default κ_d = 1: κ_c = 0.5 and 1 leave no error bound.
    let mut printed = Scenario::default();
    printed.sim.dt = 0.001;
    printed.sim.t_f = 0.3;
    let kappa_c = Axis::parse("task.kappa_c=0.5:1.5:3", &printed).unwrap();
    let sweep = Sweep::new(printed, vec![kappa_c], Metric::Status, 1).unwrap();
    for scheme in [Scheme::Direct, Scheme::Smc] {
        for c in 0..2 {
            let r = sweep.check(c, scheme).unwrap_err();
            assert_eq!(r.why, NotAllowed::Scenario);
            assert_eq!(r.error.field(), "task.kappa_c[0]");
            assert!(
                r.error.to_string().contains("must be > task.kappa_d[0] = 1"),
                "{}",
                r.error
            );
        }
        assert!(sweep.check(2, scheme).is_ok());
    }
    let refused = sweep.refused(1, NotAllowed::Scenario);
    assert_eq!(sweep.header(), "task.kappa_c,ran,t_end\n");
    assert_eq!(sweep.line(&refused), "1,,\n");
    // The reason is read back from the definition: here the scenario's own rules.
    assert_eq!(sweep.parse_line("1,,"), Some(refused));
    assert_eq!(
        sweep.parse_line("1.5,,").and_then(|c| c.not_allowed),
        Some(NotAllowed::InitialError)
    );
    assert_eq!(NotAllowed::Scenario.short(), "not a valid scenario");
    assert_eq!(NotAllowed::InitialError.short(), "initial error ≥ its bound κ");
}

/// Maps are drawn natively only: in WASM, text is measured by the page's DOM.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn maps_draw_in_either_theme_with_the_marks_that_fit_them() {
    use els_playground::plot::{map_svg, MapMark, Theme};
    use els_playground::sweep::{Cell, Outcome};
    let sweep = Sweep::new(
        base(),
        vec![axis("task.kappa_c=0.1:0.3:3"), axis("task.delta=0.1:0.7:2")],
        Metric::Status,
        1,
    )
    .unwrap();
    let cells: Vec<Cell> = (0..sweep.len())
        .map(|c| match sweep.check(c, Scheme::Direct) {
            Ok(_) => sweep.cell(
                c,
                &[Outcome {
                    ran: c % 2 == 0,
                    t_end: 0.3,
                    metric: 0.0,
                }],
            ),
            Err(r) => sweep.refused(c, r.why),
        })
        .collect();
    assert_eq!(cells.iter().filter(|c| !c.is_allowed()).count(), 4);
    let marks = [
        MapMark::parse("kappa-c (κ = 0.3)=0.3,0.7", &sweep).unwrap(),
        MapMark {
            name: "off the map".into(),
            at: vec![9.0, 0.1],
        },
    ];
    assert!(marks[1].fits(&sweep).unwrap_err().contains("lies off the map"));
    let light = map_svg(&sweep, &cells, Scheme::Direct, &Theme::LIGHT, &marks).unwrap();
    let dark = map_svg(&sweep, &cells, Scheme::Direct, &Theme::DARK, &marks).unwrap();
    for svg in [&light, &dark] {
        for text in [
            "ran to the end",
            "stopped",
            "not allowed: initial error ≥ its bound κ",
            "\nkappa-c (κ = 0.3)\n",
            "#808080",
        ] {
            assert!(svg.contains(text), "the map lacks {text:?}");
        }
        assert!(!svg.contains("off the map"), "a mark off the map is left out");
    }
    // The dark theme's background and text; the light one's white.
    for colour in ["#202226", "#E8E8EA"] {
        assert!(dark.contains(colour) && !light.contains(colour), "{colour}");
    }
    assert!(light.contains("#FFFFFF") && !dark.contains("#FFFFFF"));
    // Without refused cells or marks, neither legend entry nor label.
    let plain: Vec<Cell> = (0..sweep.len())
        .map(|c| {
            sweep.cell(
                c,
                &[Outcome {
                    ran: true,
                    t_end: 0.3,
                    metric: 0.0,
                }],
            )
        })
        .collect();
    let svg = map_svg(&sweep, &plain, Scheme::Direct, &Theme::LIGHT, &[]).unwrap();
    assert!(!svg.contains("not allowed") && !svg.contains("#808080"));
}

/// Maps are drawn natively only (see above).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn cells_not_run_yet_are_drawn_faded_and_counted_in_the_legend() {
    use els_playground::plot::{draw_map, map_svg, Theme};
    use els_playground::sweep::{Cell, Outcome};
    use plotters::prelude::*;
    let draw = |sweep: &Sweep, cells: &[Cell], not_run: &[bool]| {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 720)).into_drawing_area();
            draw_map(&root, sweep, cells, not_run, Scheme::Direct, &Theme::LIGHT, &[]).unwrap();
            root.present().unwrap();
        }
        svg
    };
    let faded = |svg: &str| svg.matches("opacity=\"0.3\"").count();
    for (vary, metric) in [
        (
            vec!["task.kappa_c=0.1:0.3:3", "task.delta=0.1:0.7:4"],
            Metric::Status,
        ),
        (vec!["task.delta=0.1:0.7:5"], Metric::StopTime),
    ] {
        let sweep = Sweep::new(base(), vary.iter().map(|v| axis(v)).collect(), metric, 1).unwrap();
        let cells: Vec<Cell> = (0..sweep.len())
            .map(|c| {
                sweep.cell(
                    c,
                    &[Outcome {
                        ran: c % 3 != 0,
                        t_end: 0.1 * c as f64,
                        metric: 0.0,
                    }],
                )
            })
            .collect();
        let n = sweep.len();
        let mut not_run = vec![false; n];
        // A finished map draws as map_svg does: nothing faded, no legend entry.
        let finished = draw(&sweep, &cells, &not_run);
        assert_eq!(
            finished,
            map_svg(&sweep, &cells, Scheme::Direct, &Theme::LIGHT, &[]).unwrap()
        );
        assert_eq!(faded(&finished), 0);
        assert!(!finished.contains("not run"));
        for c in [1, 2] {
            not_run[c] = true;
        }
        let stopped = draw(&sweep, &cells, &not_run);
        assert!(
            stopped.contains(&format!("not run (2 of {n} cells)")),
            "{vary:?}: the legend counts the cells not run"
        );
        // One faded rectangle a cell not run, and the legend's swatch.
        assert_eq!(faded(&stopped), 2 + 1, "{vary:?}");
    }
}

#[test]
fn an_error_fraction_axis_sets_q0_so_that_the_largest_error_is_that_share_of_its_bound() {
    // The printed scenario: κ_d = 1, e1(0) = q0 - q_d(0) = [0.2, 0.1].
    let mut printed = Scenario::default();
    printed.sim.dt = 0.001;
    printed.sim.t_f = 0.3;
    let f = Axis::parse("e0/kappa=0.1:1.1:6", &printed).unwrap();
    assert_eq!(
        (f.path.as_str(), f.field.path, f.index, f.kind),
        ("e0/kappa", "task.q0", None, AxisKind::ErrorFraction)
    );
    assert_eq!(
        f.label(),
        "e0/kappa: initial error / its bound κ (largest over the DOFs)"
    );
    // A field's axis is named as the map's menus name it, with its unit.
    assert_eq!(
        axis("task.delta=0.1:1:3").label(),
        "δ, error-shaping constant, every DOF"
    );
    assert_eq!(
        axis("task.kappa_c=0.5:1:3").label(),
        "κ_c, output bound |q| < κ_c, every DOF (rad)"
    );
    assert_eq!(
        axis("task.q0[1]=0:0.2:3").label(),
        format!("{}, joint 2 (rad)", axis("task.q0[1]=0:0.2:3").field.label)
    );
    assert_eq!(axis("direct.k=1:10:3").label(), "k, direct gain");
    let kappa_c = Axis::parse("task.kappa_c=1.1:1.5:3", &printed).unwrap();
    let sweep = Sweep::new(printed.clone(), vec![kappa_c, f], Metric::Status, 1).unwrap();
    for c in 0..sweep.len() {
        let [kc, f] = sweep.point(c)[..] else {
            unreachable!()
        };
        let s = match sweep.scenario(c) {
            Ok(s) => s,
            Err(e) => panic!("cell {c}: {e}"),
        };
        let kappa = kc - 1.0;
        let e = s.initial_error();
        // The base's direction (joint 2 at half joint 1), the largest ratio f.
        assert!((e[0] - f * kappa).abs() <= 1e-15, "cell {c}: {e:?}");
        assert!((e[1] - 0.5 * f * kappa).abs() <= 1e-15, "cell {c}: {e:?}");
        // Nothing else differs from the base but κ_c.
        let mut expected = printed.clone();
        expected.task.kappa_c = vec![kc, kc];
        expected.task.q0 = s.task.q0.clone();
        assert_eq!(s, expected);
        // A constrained law may start from f < 1 only; the others from any f.
        let refused = sweep.check(c, Scheme::Direct).err().map(|r| r.why);
        let expected = (f >= 1.0).then_some(NotAllowed::InitialError);
        assert_eq!(refused, expected, "cell {c}: f = {f}");
        assert!(sweep.check(c, Scheme::Damwooc).is_ok());
    }
    // At κ_c = 1.22 and f = 0.2/0.22 the cell is the printed scenario, to rounding.
    let printed_f = 0.2 / (1.22 - 1.0);
    let one = Sweep::new(
        printed.clone(),
        vec![
            Axis::parse("task.kappa_c=1.22:1.3:2", &printed).unwrap(),
            Axis::parse(&format!("e0/kappa={printed_f}:1:2"), &printed).unwrap(),
        ],
        Metric::Status,
        1,
    )
    .unwrap();
    let q0 = one.scenario(0).unwrap().task.q0;
    assert!(
        (q0[0] - 0.2).abs() < 1e-15 && (q0[1] - 1.1).abs() < 1e-15,
        "{q0:?}"
    );
}

#[test]
fn bad_error_fraction_axes_say_why() {
    let mut at_reference = base();
    at_reference.task.q0 = vec![0.0, 1.0];
    for (spec, s, why) in [
        (
            "e0/kappa=-0.1:0.5:3",
            base(),
            "e0/kappa = -0.1 is outside its range: must be ≥ 0 and ≤ 10",
        ),
        ("e0/kappa=0:11:3", base(), "e0/kappa = 11 is outside its range"),
        ("e0/kappa=0:0.5:1", base(), "N = 1 must be a whole number"),
        ("e0/kappa=0:0.5:3:log", base(), "log spacing needs FROM > 0"),
        (
            "e0/kappa=0.1:0.5:3",
            at_reference,
            "e0/kappa scales the scenario's initial error q0 - q_d(0), which is zero",
        ),
    ] {
        let e = Axis::parse(spec, &s).unwrap_err();
        assert!(e.contains(why), "{spec}: {e}");
    }
    let twice = Sweep::new(
        base(),
        vec![axis("e0/kappa=0.1:0.5:3"), axis("task.q0[1]=0:1:3")],
        Metric::Status,
        1,
    );
    assert!(matches!(twice, Err(SweepError::Axes(e)) if e == "e0/kappa and task.q0[1] set the same value"));
}
