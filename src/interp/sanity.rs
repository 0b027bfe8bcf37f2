//! Invariants of a built pose space, checked by [`super::PoseSpace::sanity_check`] (tests call it after
//! every build).

use super::complex::Complex;
use super::delaunay::NONE;
use super::locate::MAX_DIM;

/// Checks the complex; `None` (a single sample) is trivially valid.
pub(crate) fn check(complex: Option<&Complex>, n_samples: usize) -> Result<(), String> {
    let Some(c) = complex else {
        return if n_samples == 1 {
            Ok(())
        } else {
            Err("no triangulation for several samples".into())
        };
    };
    let k = c.dim;
    let w = k + 1;
    let mut used = vec![false; n_samples];
    let mut bary = [0.0; MAX_DIM + 1];
    for s in 0..c.len() {
        let verts = c.simplex(s);
        for (j, &v) in verts.iter().enumerate() {
            if (v as usize) < n_samples {
                used[v as usize] = true;
            }
            c.barycentric(s, c.vertex(v), &mut bary);
            for (i, &b) in bary[..w].iter().enumerate() {
                let expected = if i == j { 1.0 } else { 0.0 };
                if (b - expected).abs() > 1e-7 {
                    return Err(format!(
                        "simplex {s} is degenerate (barycentric {b} at its vertex {j})"
                    ));
                }
            }
            let n = c.neighbor(s, j);
            if n == NONE {
                continue;
            }
            let back = (0..w)
                .filter(|&i| c.neighbor(n as usize, i) == s as u32)
                .count();
            if back != 1 {
                return Err(format!(
                    "simplex {s}: neighbour {n} does not link back once"
                ));
            }
            let shared = c
                .simplex(n as usize)
                .iter()
                .filter(|v| verts.contains(v))
                .count();
            if shared != k {
                return Err(format!(
                    "simplices {s} and {n} share {shared} vertices, not {k}"
                ));
            }
        }
    }
    if let Some(v) = used.iter().position(|&u| !u) {
        return Err(format!("sample {v} is no vertex of the triangulation"));
    }
    for (i, members) in c.virtual_members.iter().enumerate() {
        let v = c.vertex((n_samples + i) as u32);
        for d in 0..k {
            let mean = members.iter().map(|&m| c.vertex(m)[d]).sum::<f64>() / members.len() as f64;
            if (mean - v[d]).abs() > 1e-12 {
                return Err(format!(
                    "virtual vertex {i} is not the centroid of its face"
                ));
            }
        }
    }
    for f in 0..c.hull.facets.len() {
        let (_, slot) = c.hull_facet(f);
        for j in 0..w {
            if j != slot && c.hull.ridge_neighbors[f * w + j] == NONE {
                return Err(format!("hull facet {f} has an open ridge"));
            }
        }
    }
    check_empty_spheres(c)
}

/// Every Delaunay cell's circumsphere passes through all its samples and holds no other sample.
fn check_empty_spheres(c: &Complex) -> Result<(), String> {
    let k = c.dim;
    for (index, cell) in c.cells.iter().enumerate() {
        let Some((center, r2)) = circumsphere(c, cell) else {
            return Err(format!("cell {index} has no circumsphere"));
        };
        let scale = r2.max(1e-300);
        for v in 0..c.n_samples as u32 {
            let p = c.vertex(v);
            let d2: f64 = (0..k).map(|d| (p[d] - center[d]).powi(2)).sum();
            let on = cell.binary_search(&v).is_ok();
            if on && (d2 - r2).abs() > 1e-7 * scale {
                return Err(format!("cell {index}: sample {v} is not on its sphere"));
            }
            if !on && d2 < r2 * (1.0 - 1e-9) {
                return Err(format!(
                    "cell {index}: sample {v} lies inside its circumsphere"
                ));
            }
        }
    }
    Ok(())
}

/// The sphere through the first affinely independent `k + 1` samples of a cell.
fn circumsphere(c: &Complex, cell: &[u32]) -> Option<(Vec<f64>, f64)> {
    let k = c.dim;
    let base = c.vertex(cell[0]);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut picked: Vec<Vec<f64>> = Vec::new();
    for &v in &cell[1..] {
        let p = c.vertex(v);
        let mut r: Vec<f64> = (0..k).map(|d| p[d] - base[d]).collect();
        let raw = r.clone();
        for b in &picked {
            let dot: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
            r.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
        }
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        let scale = raw.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 1e-9 * scale {
            picked.push(r.iter().map(|x| x / norm).collect());
            rows.push(raw);
        }
        if rows.len() == k {
            break;
        }
    }
    if rows.len() < k {
        return None;
    }
    // Solve 2 (p_i - base) . x = |p_i - base|^2 for the center offset x.
    let mut a: Vec<f64> = Vec::with_capacity(k * (k + 1));
    for r in &rows {
        a.extend(r.iter().map(|x| 2.0 * x));
        a.push(r.iter().map(|x| x * x).sum());
    }
    for col in 0..k {
        let piv = (col..k).max_by(|&x, &y| {
            a[x * (k + 1) + col]
                .abs()
                .total_cmp(&a[y * (k + 1) + col].abs())
        })?;
        for j in 0..=k {
            a.swap(col * (k + 1) + j, piv * (k + 1) + j);
        }
        let p = a[col * (k + 1) + col];
        if p == 0.0 {
            return None;
        }
        for r in 0..k {
            if r != col {
                let f = a[r * (k + 1) + col] / p;
                for j in col..=k {
                    a[r * (k + 1) + j] -= f * a[col * (k + 1) + j];
                }
            }
        }
    }
    let x: Vec<f64> = (0..k)
        .map(|i| a[i * (k + 1) + k] / a[i * (k + 1) + i])
        .collect();
    let r2 = x.iter().map(|v| v * v).sum();
    let center = (0..k).map(|d| base[d] + x[d]).collect();
    Some((center, r2))
}
