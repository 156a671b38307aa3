//! The order in which a map fills in: coarse lattices of the grid first, each a
//! full picture of the map, and the finished cell that stands in for one not yet
//! run.

/// The cells of an `nx` × `ny` grid (cell i·ny + j, as [`Sweep::point`](super::Sweep::point) counts) in
/// the order a map fills in best: every s-th point of each axis first, s the largest
/// power of two that leaves at least two points on the longer axis, then the new
/// cells of every s/2-th point, and so on down to every cell. Each of these lattices
/// is a full picture of the map ([`levels`] counts them).
pub fn coarse_to_fine(nx: usize, ny: usize) -> Vec<usize> {
    let mut step = coarsest_step(nx, ny);
    let mut taken = vec![false; nx * ny];
    let mut order = Vec::with_capacity(nx * ny);
    loop {
        for i in (0..nx).step_by(step) {
            for j in (0..ny).step_by(step) {
                let c = i * ny + j;
                if !taken[c] {
                    taken[c] = true;
                    order.push(c);
                }
            }
        }
        if step == 1 {
            return order;
        }
        step /= 2;
    }
}

/// Every how many points of each axis the first picture of [`coarse_to_fine`] takes.
fn coarsest_step(nx: usize, ny: usize) -> usize {
    let mut step = 1;
    while step * 2 * 2 <= nx.max(ny) {
        step *= 2;
    }
    step
}

/// How many of [`coarse_to_fine`]'s cells make each of its pictures, coarsest
/// first: the last is every cell.
pub fn levels(nx: usize, ny: usize) -> Vec<usize> {
    let mut step = coarsest_step(nx, ny);
    let mut out = Vec::new();
    loop {
        out.push(nx.div_ceil(step) * ny.div_ceil(step));
        if step == 1 {
            return out;
        }
        step /= 2;
    }
}

/// The finished cell that stands for cell `c` of an `nx` × `ny` grid while the map
/// fills in: `c` itself when `done`, else the cell at the lower corner of the
/// smallest coarser block of [`coarse_to_fine`] that holds `c` and is done.
pub fn stand_in(c: usize, ny: usize, done: &[bool]) -> Option<usize> {
    let (i, j) = (c / ny, c % ny);
    let mut step = 1;
    while step <= done.len() {
        let corner = (i - i % step) * ny + (j - j % step);
        if done.get(corner).copied().unwrap_or(false) {
            return Some(corner);
        }
        step *= 2;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_fills_coarse_cells_first_and_every_cell_once() {
        let order = coarse_to_fine(32, 32);
        // A 2 × 2 lattice first, then 4 × 4, 8 × 8, 16 × 16, 32 × 32.
        assert_eq!(levels(32, 32), vec![4, 16, 64, 256, 1024]);
        assert_eq!(&order[..4], &[0, 16, 16 * 32, 16 * 32 + 16]);
        assert_eq!(order[4], 8);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..1024).collect::<Vec<_>>());
        for (level, step) in [(16, 8), (64, 4), (256, 2)] {
            assert!(order[..level]
                .iter()
                .all(|&c| (c / 32) % step == 0 && (c % 32) % step == 0));
        }
        // One axis, and grids too small to coarsen.
        assert_eq!(coarse_to_fine(9, 1)[..3], [0, 4, 8]);
        assert_eq!(levels(9, 1), vec![3, 5, 9]);
        assert_eq!(coarse_to_fine(3, 2), vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(levels(3, 2), vec![6]);
    }

    #[test]
    fn an_unfinished_cell_stands_in_for_by_its_coarse_block_corner() {
        let mut done = vec![false; 64];
        assert_eq!(stand_in(9, 8, &done), None);
        done[0] = true;
        assert_eq!(stand_in(9, 8, &done), Some(0));
        done[2 * 8 + 2] = true;
        // Cell (3, 3): its 2-block corner (2, 2) is done.
        assert_eq!(stand_in(3 * 8 + 3, 8, &done), Some(2 * 8 + 2));
        done[3 * 8 + 3] = true;
        assert_eq!(stand_in(3 * 8 + 3, 8, &done), Some(3 * 8 + 3));
    }
}
