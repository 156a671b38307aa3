//! `els scale`: every scheme on the n-link arm for each number of links of a range,
//! with its network learning and with its weights at zero, one run after another
//! (their wall times, the fastest of `--repeat`, are the study's cost figures), written as scale.csv, a
//! summary and scale.svg.

use std::time::Instant;

use els_playground::model::nlink;
use els_playground::scale::{arm_of, scale_csv, summary, without_network, ScaleLine};
use els_playground::{plot, simulate};

use crate::cli::{parse_schemes, ScaleArgs};
use crate::files::{create, say, write};

/// `els scale`: the study over the links of `--links`.
pub fn scale(args: &ScaleArgs) -> Result<(), String> {
    let links = parse_links(&args.links)?;
    if !(1..=20).contains(&args.repeat) {
        return Err(format!("--repeat {}: must be from 1 to 20", args.repeat));
    }
    let base = args.setup.scenario()?;
    let schemes = parse_schemes(&args.schemes)?;
    let arms = links
        .iter()
        .map(|&n| arm_of(&base, n).map_err(|e| format!("{n} links: {e}")))
        .collect::<Result<Vec<_>, _>>()?;
    create(&args.out)?;
    let start = Instant::now();
    let mut lines = Vec::new();
    for (&n, arm) in links.iter().zip(&arms) {
        for &scheme in &schemes {
            for (network, scenario) in [(true, arm.clone()), (false, without_network(arm))] {
                let (run, seconds) = fastest(args.repeat, || simulate(&scenario, scheme))
                    .map_err(|e| format!("{n} links, {scheme}: {e}"))?;
                lines.push(ScaleLine::of(&run, n, network, seconds, &scenario.network));
            }
        }
    }
    write(&args.out.join("scale.csv"), &scale_csv(&lines))?;
    let text = summary(&lines);
    write(&args.out.join("summary.md"), &text)?;
    write(
        &args.out.join("scale.svg"),
        &plot::scale_svg(&lines, &plot::Theme::LIGHT)?,
    )?;
    say(&text)?;
    say(&format!(
        "simulated {} runs ({} numbers of links, {} schemes, network learning and at zero) in {:.1} s wall time, one after another; wrote {}\n",
        lines.len(),
        links.len(),
        schemes.len(),
        start.elapsed().as_secs_f64(),
        args.out.display()
    ))
}

/// The result of `run` with the fastest of `repeat` wall times, in s.
fn fastest<T, E>(repeat: u32, mut run: impl FnMut() -> Result<T, E>) -> Result<(T, f64), E> {
    let mut best: Option<(T, f64)> = None;
    for _ in 0..repeat {
        let begun = Instant::now();
        let result = run()?;
        let seconds = begun.elapsed().as_secs_f64();
        if best.as_ref().is_none_or(|(_, b)| seconds < *b) {
            best = Some((result, seconds));
        }
    }
    Ok(best.expect("at least one run"))
}

/// The numbers of links `A..B` or `A,B,C` names, each from 2 to 8, in the order given.
fn parse_links(text: &str) -> Result<Vec<usize>, String> {
    let refuse = || {
        format!(
            "--links {text}: give a range A..B or a list A,B,C of whole numbers from {} to {}",
            nlink::MIN_LINKS,
            nlink::MAX_LINKS
        )
    };
    let number = |t: &str| {
        t.trim()
            .parse::<usize>()
            .ok()
            .filter(|n| (nlink::MIN_LINKS..=nlink::MAX_LINKS).contains(n))
            .ok_or_else(refuse)
    };
    let links: Vec<usize> = match text.split_once("..") {
        Some((a, b)) => {
            let (a, b) = (number(a)?, number(b)?);
            if a > b {
                return Err(refuse());
            }
            (a..=b).collect()
        }
        None => text.split(',').map(number).collect::<Result<_, _>>()?,
    };
    Ok(links)
}
