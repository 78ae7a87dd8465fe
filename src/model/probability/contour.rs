//! Contour lines of a value on a regular grid, by marching squares (Lorensen & Cline 1987 in
//! two dimensions): in each cell the level is crossed on an edge whose two corners lie on either
//! side of it, at the point of linear interpolation between them; a cell with two opposite
//! corners above the level and two below (a saddle) is resolved by the mean of its corners.
//!
//! The lines come as segments, each within one cell, in the grid's own coordinates: what the
//! chart draws and the SVG writes, with no joining needed. A value ≥ the level counts as above.

use serde::Serialize;

/// One level's contour: segments [[x0, y0], [x1, y1]].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Contour {
    pub level: f64,
    pub segments: Vec<[[f64; 2]; 2]>,
}

/// The contour of `value(i, j)` at `level` on the grid `xs` × `ys`.
pub fn contour(xs: &[f64], ys: &[f64], value: impl Fn(usize, usize) -> f64, level: f64) -> Contour {
    contours(xs, ys, value, &[level]).pop().unwrap_or(Contour {
        level,
        segments: Vec::new(),
    })
}

/// The contours of `value(i, j)` at each of `levels`, in their order. The values are read once,
/// and each point's sides of up to 32 levels are kept as the bits of one word: a cell whose four
/// corners have the same word crosses no level and is passed over at once (most cells).
pub fn contours(xs: &[f64], ys: &[f64], value: impl Fn(usize, usize) -> f64, levels: &[f64]) -> Vec<Contour> {
    let n = ys.len();
    let v: Vec<f64> = (0..xs.len() * n).map(|k| value(k / n, k % n)).collect();
    let mut out = Vec::with_capacity(levels.len());
    for group in levels.chunks(32) {
        let sides: Vec<u32> = v
            .iter()
            .map(|&x| {
                group
                    .iter()
                    .enumerate()
                    .fold(0, |w, (b, &l)| w | (u32::from(x >= l) << b))
            })
            .collect();
        let mut lines: Vec<Vec<[[f64; 2]; 2]>> = vec![Vec::new(); group.len()];
        for i in 1..xs.len() {
            for j in 1..n {
                // The corners anticlockwise from (i − 1, j − 1); edge k runs from corner k to k + 1.
                let at = [(i - 1) * n + j - 1, i * n + j - 1, i * n + j, (i - 1) * n + j];
                let w = at.map(|a| sides[a]);
                let differ = (w[0] ^ w[1]) | (w[1] ^ w[2]) | (w[2] ^ w[3]);
                if differ == 0 {
                    continue;
                }
                let c = [(i - 1, j - 1), (i, j - 1), (i, j), (i - 1, j)];
                let vs = at.map(|a| v[a]);
                for (b, (&level, segments)) in group.iter().zip(lines.iter_mut()).enumerate() {
                    if differ >> b & 1 == 1 {
                        let above = w.map(|x| x >> b & 1 == 1);
                        cell(xs, ys, c, vs, above, level, segments);
                    }
                }
            }
        }
        out.extend(
            group
                .iter()
                .zip(lines)
                .map(|(&level, segments)| Contour { level, segments }),
        );
    }
    out
}

/// Where the level crosses edge `k` of the cell with corners `c` and values `v` (from corner k
/// to corner k + 1), by linear interpolation.
fn crossing(xs: &[f64], ys: &[f64], c: [(usize, usize); 4], v: [f64; 4], level: f64, k: usize) -> [f64; 2] {
    let (a, b) = (k, (k + 1) % 4);
    let t = (level - v[a]) / (v[b] - v[a]);
    let (pa, pb) = (c[a], c[b]);
    [
        xs[pa.0] + t * (xs[pb.0] - xs[pa.0]),
        ys[pa.1] + t * (ys[pb.1] - ys[pa.1]),
    ]
}

/// The segments of one cell that the level crosses (`above`: its corners' sides, not all the
/// same), by linear interpolation on the crossed edges; a saddle by the mean of the corners.
fn cell(
    xs: &[f64],
    ys: &[f64],
    c: [(usize, usize); 4],
    v: [f64; 4],
    above: [bool; 4],
    level: f64,
    segments: &mut Vec<[[f64; 2]; 2]>,
) {
    let point = |k: usize| crossing(xs, ys, c, v, level, k);
    // The crossed edges, in order: two, or four at a saddle.
    let mut crossed = [0; 4];
    let mut m = 0;
    for k in 0..4 {
        if above[k] != above[(k + 1) % 4] {
            crossed[m] = k;
            m += 1;
        }
    }
    if m == 2 {
        segments.push([point(crossed[0]), point(crossed[1])]);
    } else {
        // A saddle: cut off each corner on the other side from the cell's middle, by the two
        // edges that meet at it (edges k − 1 and k meet at corner k).
        let middle = v.iter().sum::<f64>() / 4.0 >= level;
        for k in (0..4).filter(|&k| above[k] != middle) {
            segments.push([point((k + 3) % 4), point(k)]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_gives_its_straight_line() {
        // v = x + y on a 1-spaced grid: the 2.5 contour is x + y = 2.5 exactly.
        let xs: Vec<f64> = (0..5).map(f64::from).collect();
        let ys = xs.clone();
        let c = contour(&xs, &ys, |i, j| xs[i] + ys[j], 2.5);
        assert!(!c.segments.is_empty());
        for s in &c.segments {
            for p in s {
                assert!((p[0] + p[1] - 2.5).abs() < 1e-12, "{p:?}");
            }
        }
        // The line crosses the 4 × 4 cells it passes: from (0, 2.5) to (2.5, 0), 5 cells.
        assert_eq!(c.segments.len(), 5);
    }

    #[test]
    fn the_levels_together_are_each_level_alone() {
        // A field with ridges, saddles and plateaus at the levels themselves.
        let xs: Vec<f64> = (0..23).map(|i| f64::from(i) * 0.5 - 3.0).collect();
        let ys: Vec<f64> = (0..17).map(|j| f64::from(j) * 7.0).collect();
        let f = |i: usize, j: usize| {
            if (8..12).contains(&i) && (4..8).contains(&j) {
                // A checkerboard: every cell inside is a saddle at every level.
                return ((i + j) % 2) as f64;
            }
            let (x, y) = (xs[i], ys[j] / 40.0);
            let v = (0.5 + 0.7 * (x * 1.3).sin() * (y * 2.1).cos()).clamp(0.0, 1.0);
            (v * 8.0).round() / 8.0
        };
        let levels = [0.1, 0.5, 0.9];
        let together = contours(&xs, &ys, f, &levels);
        for (c, &l) in together.iter().zip(&levels) {
            assert_eq!(*c, contour(&xs, &ys, f, l));
            assert_eq!(*c, cell_by_cell(&xs, &ys, f, l), "level {l}");
            assert!(c.segments.len() > 10, "level {l}");
        }
        assert!(together.iter().map(|c| c.segments.len()).sum::<usize>() > 60);
    }

    /// The contour as first written (each cell reads its four values, compares each with the
    /// level and collects its crossed edges): the grid's flags, the levels' words and the
    /// crossed edges' array must give the same segments in the same order, bit for bit.
    fn cell_by_cell(xs: &[f64], ys: &[f64], value: impl Fn(usize, usize) -> f64, level: f64) -> Contour {
        let mut segments = Vec::new();
        for i in 1..xs.len() {
            for j in 1..ys.len() {
                let c = [(i - 1, j - 1), (i, j - 1), (i, j), (i - 1, j)];
                let v = c.map(|(a, b)| value(a, b));
                let above = v.map(|x| x >= level);
                if above.iter().all(|&a| a) || above.iter().all(|&a| !a) {
                    continue;
                }
                // The interpolation on an edge is unchanged from the first form; what changed is
                // which cells and edges reach it.
                let point = |k: usize| crossing(xs, ys, c, v, level, k);
                let crossed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
                if crossed.len() == 2 {
                    segments.push([point(crossed[0]), point(crossed[1])]);
                } else {
                    let middle = v.iter().sum::<f64>() / 4.0 >= level;
                    for k in (0..4).filter(|&k| above[k] != middle) {
                        segments.push([point((k + 3) % 4), point(k)]);
                    }
                }
            }
        }
        Contour { level, segments }
    }

    #[test]
    fn a_bump_gives_a_closed_ring_and_saddles_are_split() {
        let xs: Vec<f64> = (0..3).map(f64::from).collect();
        let ys = xs.clone();
        let peak = |i: usize, j: usize| if (i, j) == (1, 1) { 1.0 } else { 0.0 };
        let c = contour(&xs, &ys, peak, 0.5);
        // One segment per cell around the peak, each end shared by two segments: a ring.
        assert_eq!(c.segments.len(), 4);
        let ends: Vec<[f64; 2]> = c.segments.iter().flatten().copied().collect();
        for e in &ends {
            assert_eq!(ends.iter().filter(|f| *f == e).count(), 2, "{e:?}");
        }
        // A checkerboard cell: two segments.
        let chess = |i: usize, j: usize| ((i + j) % 2) as f64;
        let c = contour(&xs[..2], &ys[..2], chess, 0.5);
        assert_eq!(c.segments.len(), 2);
    }
}
