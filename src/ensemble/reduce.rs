//! An ensemble's runs reduced as they arrive, in any order: per scheme, the lines
//! and the bands of members 0, 1, 2, … joined in member order (the P² estimates
//! depend on it), a member that finishes early held until its turn. What the page
//! keeps while its workers run an ensemble, so its runs.csv, table and bands are
//! those `els ensemble` writes for the same definition.

use std::collections::BTreeMap;

use super::{runs_csv, spreads_of, BandGrid, BandTrace, Bands, Ensemble, RunLine, SchemeSpread};
use crate::scheme::Scheme;

/// One finished member as a worker hands it back: its line and its band signals;
/// None for a member whose run failed (it joins nothing, in its turn).
pub type Finished = Option<(RunLine, BandTrace)>;

/// One scheme's part of a [`Reduction`].
#[derive(Clone, Debug)]
struct SchemeRuns {
    scheme: Scheme,
    /// The next member to join.
    next: u64,
    /// Members finished ahead of their turn.
    waiting: BTreeMap<u64, Finished>,
    lines: Vec<RunLine>,
    bands: Bands,
}

impl SchemeRuns {
    fn join(&mut self, finished: Finished) {
        if let Some((line, signals)) = finished {
            self.bands.add(&signals);
            self.lines.push(line);
        }
    }
}

/// The reduction of one ensemble's runs of some schemes.
#[derive(Clone, Debug)]
pub struct Reduction {
    size: u64,
    schemes: Vec<SchemeRuns>,
}

/// Why a finished member was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReductionError {
    #[error("member {k} of an ensemble of {size}")]
    Member { k: u64, size: u64 },
    #[error("{0} is not one of this ensemble's schemes")]
    Scheme(Scheme),
    #[error("member {k} of {scheme} came twice")]
    Twice { scheme: Scheme, k: u64 },
}

impl Reduction {
    /// Nothing joined yet, for the runs of `schemes` (kept in the schemes' order)
    /// over `ensemble`.
    pub fn new(ensemble: &Ensemble, schemes: &[Scheme]) -> Self {
        let grid = BandGrid::of(ensemble.base());
        let mut schemes: Vec<Scheme> = schemes.to_vec();
        schemes.sort_by_key(|s| Scheme::ALL.iter().position(|x| x == s));
        schemes.dedup();
        Self {
            size: ensemble.size(),
            schemes: schemes
                .into_iter()
                .map(|scheme| SchemeRuns {
                    scheme,
                    next: 0,
                    waiting: BTreeMap::new(),
                    lines: Vec::new(),
                    bands: Bands::new(&grid, ensemble.size()),
                })
                .collect(),
        }
    }

    /// Takes member `k` of `scheme`; it and any members waiting behind it join
    /// in member order.
    pub fn add(&mut self, scheme: Scheme, k: u64, finished: Finished) -> Result<(), ReductionError> {
        let size = self.size;
        if k >= size {
            return Err(ReductionError::Member { k, size });
        }
        let runs = self
            .schemes
            .iter_mut()
            .find(|r| r.scheme == scheme)
            .ok_or(ReductionError::Scheme(scheme))?;
        if k < runs.next || runs.waiting.contains_key(&k) {
            return Err(ReductionError::Twice { scheme, k });
        }
        runs.waiting.insert(k, finished);
        while let Some(finished) = runs.waiting.remove(&runs.next) {
            runs.join(finished);
            runs.next += 1;
        }
        Ok(())
    }

    /// After a stop: the members that finished past a gap join too, in order.
    pub fn flush(&mut self) {
        for runs in &mut self.schemes {
            for (_, finished) in std::mem::take(&mut runs.waiting) {
                runs.join(finished);
            }
        }
    }

    /// The lines joined so far, scheme by scheme, members in order.
    pub fn lines(&self) -> Vec<RunLine> {
        self.schemes
            .iter()
            .flat_map(|r| r.lines.iter().cloned())
            .collect()
    }

    /// runs.csv of the lines joined so far; None before the first.
    pub fn runs_csv(&self) -> Option<String> {
        let lines = self.lines();
        (!lines.is_empty()).then(|| runs_csv(&lines))
    }

    /// Per scheme, the spread of the lines joined so far.
    pub fn spreads(&self) -> Vec<SchemeSpread> {
        spreads_of(&self.lines())
    }

    /// The bands of `scheme`, if it is one of the ensemble's.
    pub fn bands(&self, scheme: Scheme) -> Option<&Bands> {
        self.schemes.iter().find(|r| r.scheme == scheme).map(|r| &r.bands)
    }

    /// Every scheme's bands, in the schemes' order.
    pub fn all_bands(&self) -> impl Iterator<Item = (Scheme, &Bands)> {
        self.schemes.iter().map(|r| (r.scheme, &r.bands))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::Definition;
    use crate::scenario::Scenario;

    #[test]
    fn members_join_in_member_order_whatever_order_they_finish_in() {
        let mut base = Scenario::default();
        base.sim.t_f = 0.1;
        let ensemble = Definition {
            seeds: 4,
            first_seed: 1,
            fixed_seed: false,
            perturb: vec!["plant=10%".into()],
            draw_seed: 1,
        }
        .build(base, 10)
        .unwrap();
        let grid = BandGrid::of(ensemble.base());
        let finished = |k: u64| -> Finished {
            let member = ensemble.member(k).unwrap();
            let run = crate::simulate(&member.scenario, Scheme::Direct).unwrap();
            Some((RunLine::of(&run, &member), grid.take(&run.trace)))
        };
        let mut in_order = Reduction::new(&ensemble, &[Scheme::Direct]);
        for k in 0..4 {
            in_order.add(Scheme::Direct, k, finished(k)).unwrap();
        }
        let mut shuffled = Reduction::new(&ensemble, &[Scheme::Direct]);
        for k in [2, 0, 3] {
            shuffled.add(Scheme::Direct, k, finished(k)).unwrap();
        }
        // Member 1 has not come: only member 0 has joined.
        assert_eq!(shuffled.lines().len(), 1);
        shuffled.add(Scheme::Direct, 1, finished(1)).unwrap();
        assert_eq!(shuffled.lines(), in_order.lines());
        assert_eq!(
            shuffled.bands(Scheme::Direct).unwrap().to_csv(),
            in_order.bands(Scheme::Direct).unwrap().to_csv()
        );
        assert_eq!(
            shuffled.add(Scheme::Direct, 1, None),
            Err(ReductionError::Twice {
                scheme: Scheme::Direct,
                k: 1
            })
        );
        assert_eq!(
            shuffled.add(Scheme::Direct, 4, None),
            Err(ReductionError::Member { k: 4, size: 4 })
        );
        assert_eq!(
            shuffled.add(Scheme::Smc, 0, None),
            Err(ReductionError::Scheme(Scheme::Smc))
        );

        // A stop with member 1 missing: flushing joins 2 and 3 after 0.
        let mut stopped = Reduction::new(&ensemble, &[Scheme::Direct]);
        for k in [3, 0, 2] {
            stopped.add(Scheme::Direct, k, finished(k)).unwrap();
        }
        assert!(stopped.runs_csv().is_some());
        stopped.flush();
        let members: Vec<u64> = stopped.lines().iter().map(|l| l.member).collect();
        assert_eq!(members, [0, 2, 3]);
        assert!(Reduction::new(&ensemble, &[Scheme::Direct]).runs_csv().is_none());
    }
}
