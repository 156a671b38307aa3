//! Ctrl-C while an ensemble runs: a first one lets the runs in flight finish and
//! starts no other, so that the members that finished are written; a second one
//! ends the process at once.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

/// Set by the first Ctrl-C: no run starts after it.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Whether a Ctrl-C has come since [`catch_interrupt`].
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// From here on a first Ctrl-C (SIGINT, or SIGTERM) sets [`INTERRUPTED`] and
/// says so on stderr; a second one ends the process at once (exit code 130).
pub fn catch_interrupt() -> Result<(), String> {
    // ctrlc is a native dependency only (Cargo.toml).
    #[cfg(not(target_arch = "wasm32"))]
    ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        // After the progress line, on a terminal.
        use std::io::IsTerminal;
        let end_line = if std::io::stderr().is_terminal() { "\n" } else { "" };
        eprintln!(
            "{end_line}interrupted: the runs in flight finish, then the members that finished are written (Ctrl-C again to quit at once and write nothing)"
        );
    })
    .map_err(|e| format!("cannot catch Ctrl-C: {e}"))?;
    Ok(())
}

/// `f` of 0..n on every core, started in index order, none started once
/// [`INTERRUPTED`] is set: each index's result, None for those never started.
/// Started in order, the finished runs of an interrupted batch are a prefix but
/// for the few in flight.
pub fn in_order<T: Send + Sync>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<Option<T>> {
    let next = AtomicUsize::new(0);
    let slots: Vec<OnceLock<T>> = (0..n).map(|_| OnceLock::new()).collect();
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads().min(n) {
            scope.spawn(|_| loop {
                if interrupted() {
                    break;
                }
                let j = next.fetch_add(1, Ordering::SeqCst);
                if j >= n {
                    break;
                }
                let _ = slots[j].set(f(j));
            });
        }
    });
    slots.into_iter().map(OnceLock::into_inner).collect()
}
