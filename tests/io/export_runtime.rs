//! An evaluator written from the exported JSON alone, the way a game or DCC runtime would (it follows
//! the README's reference pseudo-code and uses nothing of `posespace::interp`), agrees with the engine
//! to 1e-9 on random poses inside and outside the box: on the demo, on flat and co-spherical regions,
//! and with every extrapolation rule.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use posespace::demo::demo_project;
use posespace::rig::{
    Channel, Dof, ExtrapolationSetting, Pose, Project, Region, RegionSettings, RegionSpace,
    export::region_shapes, export_region,
};

/// The runtime: serde structs of its own and plain linear algebra.
mod runtime {
    use serde::Deserialize;

    /// Barycentric coordinates at or above `-INSIDE` count as inside.
    const INSIDE: f64 = 1e-12;
    /// A pose this close to the hull (normalised units) counts as on it.
    const ON_HULL: f64 = 1e-9;

    #[derive(Deserialize)]
    pub struct Setup {
        pub format: String,
        pub version: u32,
        dofs: Vec<Dof>,
        working_frame: Frame,
        samples: Vec<Sample>,
        vertices: Vec<Vertex>,
        simplices: Vec<Vec<usize>>,
        hull_facets: Vec<Vec<usize>>,
        pub shapes: Vec<String>,
        extrapolation: Rule,
    }

    #[derive(Deserialize)]
    struct Dof {
        normalisation: [f64; 2],
    }

    #[derive(Deserialize)]
    struct Frame {
        origin: Vec<f64>,
        basis: Vec<Vec<f64>>,
    }

    #[derive(Deserialize)]
    struct Sample {
        shape: Option<String>,
    }

    #[derive(Deserialize)]
    struct Vertex {
        working: Vec<f64>,
        members: Vec<usize>,
    }

    #[derive(Deserialize)]
    struct Rule {
        mode: String,
        radius: Option<f64>,
        rest: Option<usize>,
    }

    fn dot(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }

    fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x - y).collect()
    }

    /// Solves the square system `a x = b` (row-major rows) by Gaussian elimination with partial
    /// pivoting; `None` if it is singular.
    fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
        let n = b.len();
        for c in 0..n {
            let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
            if a[p][c].abs() < 1e-300 {
                return None;
            }
            a.swap(c, p);
            b.swap(c, p);
            for r in c + 1..n {
                let f = a[r][c] / a[c][c];
                for k in c..n {
                    a[r][k] -= f * a[c][k];
                }
                b[r] -= f * b[c];
            }
        }
        let mut x = vec![0.0; n];
        for r in (0..n).rev() {
            let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
            x[r] = (b[r] - s) / a[r][r];
        }
        Some(x)
    }

    /// Coefficients `λ` (summing to 1) of the point of the affine hull of `points` nearest to `z`.
    fn affine_coordinates(points: &[&[f64]], z: &[f64]) -> Option<Vec<f64>> {
        let base = points[0];
        let edges: Vec<Vec<f64>> = points[1..].iter().map(|p| sub(p, base)).collect();
        let gram = edges
            .iter()
            .map(|e| edges.iter().map(|f| dot(e, f)).collect())
            .collect();
        let rhs = edges.iter().map(|e| dot(e, &sub(z, base))).collect();
        let mu = solve(gram, rhs)?;
        let mut lambda = vec![1.0 - mu.iter().sum::<f64>()];
        lambda.extend(mu);
        Some(lambda)
    }

    /// Clamps small negatives to 0 and rescales to sum 1.
    fn clamp_normalise(lambda: &mut [f64]) {
        lambda.iter_mut().for_each(|l| *l = l.max(0.0));
        let total: f64 = lambda.iter().sum();
        if total > 0.0 {
            lambda.iter_mut().for_each(|l| *l /= total);
        }
    }

    impl Setup {
        fn vertex(&self, v: usize) -> &[f64] {
            &self.vertices[v].working
        }

        /// Adds `scale * λ_j` of each vertex to its member samples, shared equally.
        fn spread(&self, vertices: &[usize], lambda: &[f64], scale: f64, w: &mut [f64]) {
            for (&v, &l) in vertices.iter().zip(lambda) {
                let members = &self.vertices[v].members;
                for &m in members {
                    w[m] += scale * l / members.len() as f64;
                }
            }
        }

        /// The simplex holding `z` and its barycentric coordinates, by a linear scan.
        fn locate(&self, z: &[f64]) -> Option<(usize, Vec<f64>)> {
            self.simplices.iter().enumerate().find_map(|(s, verts)| {
                let points: Vec<&[f64]> = verts.iter().map(|&v| self.vertex(v)).collect();
                let mut lambda = affine_coordinates(&points, z)?;
                if lambda.iter().all(|&l| l >= -INSIDE) {
                    clamp_normalise(&mut lambda);
                    Some((s, lambda))
                } else {
                    None
                }
            })
        }

        /// The nearest point of the hull: `(facet, coordinates in it, distance)`, trying every sub-face
        /// of every facet.
        fn nearest_on_hull(&self, z: &[f64]) -> (usize, Vec<f64>, f64) {
            let mut best = (0, Vec::new(), f64::INFINITY);
            for (f, verts) in self.hull_facets.iter().enumerate() {
                for mask in 1u32..(1 << verts.len()) {
                    let subset: Vec<usize> =
                        (0..verts.len()).filter(|&j| mask & (1 << j) != 0).collect();
                    let points: Vec<&[f64]> =
                        subset.iter().map(|&j| self.vertex(verts[j])).collect();
                    let Some(mu) = affine_coordinates(&points, z) else {
                        continue;
                    };
                    if mu.iter().any(|&m| m < -INSIDE) {
                        continue;
                    }
                    let mut lambda = vec![0.0; verts.len()];
                    for (&j, &m) in subset.iter().zip(&mu) {
                        lambda[j] = m;
                    }
                    clamp_normalise(&mut lambda);
                    let x: Vec<f64> = (0..z.len())
                        .map(|c| {
                            (0..verts.len())
                                .map(|j| lambda[j] * self.vertex(verts[j])[c])
                                .sum()
                        })
                        .collect();
                    let d = sub(&x, z).iter().map(|e| e * e).sum::<f64>().sqrt();
                    if d < best.2 {
                        best = (f, lambda, d);
                    }
                }
            }
            best
        }

        /// Where the segment from `r` (inside) to `z` (outside) leaves the hull: `(facet, coordinates)`.
        fn radial_exit(&self, r: &[f64], z: &[f64]) -> Option<(usize, Vec<f64>)> {
            let k = z.len();
            self.hull_facets.iter().enumerate().find_map(|(f, verts)| {
                // Unknowns (μ_1..μ_k, t): Σ μ_j F_j - t (z - r) = r, Σ μ_j = 1.
                let mut a = vec![vec![0.0; k + 1]; k + 1];
                let mut b = vec![0.0; k + 1];
                for c in 0..k {
                    for (j, &v) in verts.iter().enumerate() {
                        a[c][j] = self.vertex(v)[c];
                    }
                    a[c][k] = -(z[c] - r[c]);
                    b[c] = r[c];
                }
                a[k][..k].fill(1.0);
                b[k] = 1.0;
                let x = solve(a, b)?;
                let t = x[k];
                let mut mu = x[..k].to_vec();
                if (-INSIDE..=1.0 + INSIDE).contains(&t) && mu.iter().all(|&m| m >= -INSIDE) {
                    clamp_normalise(&mut mu);
                    Some((f, mu))
                } else {
                    None
                }
            })
        }

        /// The weight of every shape (in [`Setup::shapes`] order) at `pose` (DOF units).
        pub fn evaluate(&self, pose: &[f64]) -> Vec<f64> {
            // 1. Normalise, 2. project to working coordinates, keeping the off-subspace distance.
            let u: Vec<f64> = pose
                .iter()
                .zip(&self.dofs)
                .map(|(x, d)| (x - d.normalisation[0]) / (d.normalisation[1] - d.normalisation[0]))
                .collect();
            let frame = &self.working_frame;
            let delta = sub(&u, &frame.origin);
            let z: Vec<f64> = frame.basis.iter().map(|b| dot(b, &delta)).collect();
            let mut residual = delta.clone();
            for (b, &zr) in frame.basis.iter().zip(&z) {
                for c in 0..residual.len() {
                    residual[c] -= zr * b[c];
                }
            }
            let off = dot(&residual, &residual).sqrt();
            // 3. The simplex holding z, else 4. the nearest hull point.
            let (verts, lambda, inside, d_in) = match self.locate(&z) {
                Some((s, l)) => (self.simplices[s].clone(), l, true, 0.0),
                None => {
                    let (f, l, d) = self.nearest_on_hull(&z);
                    (self.hull_facets[f].clone(), l, false, d)
                }
            };
            let distance = off.hypot(d_in);
            // 5. Spread over the samples, 6. apply the extrapolation rule.
            let mut w = vec![0.0; self.samples.len()];
            let rule = &self.extrapolation;
            match rule.mode.as_str() {
                "fade" if distance > ON_HULL => {
                    let t = (distance / rule.radius.unwrap()).min(1.0);
                    let fade = t * t * (3.0 - 2.0 * t);
                    self.spread(&verts, &lambda, 1.0 - fade, &mut w);
                    w[rule.rest.unwrap()] += fade;
                }
                "radial" if distance > ON_HULL && !inside => {
                    let rest = self.vertex(rule.rest.unwrap()).to_vec();
                    match self.radial_exit(&rest, &z) {
                        Some((f, mu)) => self.spread(&self.hull_facets[f], &mu, 1.0, &mut w),
                        None => self.spread(&verts, &lambda, 1.0, &mut w),
                    }
                }
                _ => self.spread(&verts, &lambda, 1.0, &mut w),
            }
            // 7. Sum per shape.
            let mut out = vec![0.0; self.shapes.len()];
            for (sample, weight) in self.samples.iter().zip(&w) {
                if let Some(shape) = &sample.shape
                    && let Some(c) = self.shapes.iter().position(|s| s == shape)
                {
                    out[c] += weight;
                }
            }
            out
        }
    }
}

/// A seeded splitmix64 stream of numbers in `[0, 1)`.
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        x ^= x >> 31;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The engine's weight of every shape of the region at `pose`.
fn engine_weights(space: &RegionSpace, shapes: usize, pose: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; shapes];
    for &(sample, w) in space.space.weights(pose).entries() {
        if let Some(c) = space.sample_shape[sample] {
            out[c] += w;
        }
    }
    out
}

/// Exports region 0 of `project` to JSON, parses it with the runtime and compares both at `count`
/// random poses spread over the DOF box and half its width beyond each side, plus every sample pose.
#[allow(clippy::print_stderr)]
fn agree(project: &Project, count: usize, seed: u64) -> runtime::Setup {
    let region = &project.regions[0];
    let json = export_region(project, 0).unwrap().to_json();
    let setup: runtime::Setup = serde_json::from_str(&json).unwrap();
    assert_eq!(setup.format, "posespace-region-setup");
    assert_eq!(setup.version, 1);
    let shapes = region_shapes(region);
    assert_eq!(setup.shapes, shapes);
    let space = RegionSpace::build(region, &shapes).unwrap();
    let mut random = Random(seed);
    let mut poses: Vec<Vec<f64>> = region
        .poses
        .iter()
        .filter(|p| p.enabled)
        .map(|p| p.values.clone())
        .collect();
    for _ in 0..count {
        poses.push(
            region
                .dofs
                .iter()
                .map(|d| d.min + (d.max - d.min) * (2.0 * random.next() - 0.5))
                .collect(),
        );
    }
    let mut worst = 0.0f64;
    for pose in &poses {
        let want = engine_weights(&space, shapes.len(), pose);
        let got = setup.evaluate(pose);
        for (c, (a, b)) in got.iter().zip(&want).enumerate() {
            worst = worst.max((a - b).abs());
            assert!(
                (a - b).abs() <= 1e-9,
                "region {}: pose {pose:?}, shape {}: runtime {a}, engine {b}",
                region.name,
                shapes[c]
            );
        }
    }
    eprintln!("{}: worst difference {worst:e}", region.name);
    setup
}

fn dof(name: &str, channel: Channel, min: f64, max: f64) -> Dof {
    Dof {
        name: name.into(),
        joint: format!("j_{name}"),
        channel,
        rotation_order: Default::default(),
        min,
        max,
        default: 0.0,
    }
}

fn pose(name: &str, values: &[f64], shape: bool) -> Pose {
    Pose {
        name: name.into(),
        values: values.to_vec(),
        shape: shape.then(|| format!("m/{name}")),
        enabled: true,
    }
}

fn project_of(dofs: Vec<Dof>, poses: Vec<Pose>, extrapolation: ExtrapolationSetting) -> Project {
    Project {
        mesh: "m.glb".into(),
        sculpted: Default::default(),
        regions: vec![Region {
            name: "r".into(),
            dofs,
            poses,
            settings: RegionSettings {
                ranges: None,
                extrapolation,
                rest_pose: Some("rest".into()),
            },
        }],
    }
}

/// A square of four poses (co-circular: its cell is split from a virtual centroid) and a rest pose off
/// the square, in a 3-DOF region whose last DOF never moves.
fn flat_square(extrapolation: ExtrapolationSetting) -> Project {
    let dofs = vec![
        dof("a", Channel::RotateX, 0.0, 90.0),
        dof("b", Channel::RotateY, 0.0, 90.0),
        dof("c", Channel::RotateZ, -45.0, 45.0),
    ];
    let poses = vec![
        pose("rest", &[45.0, -30.0, 10.0], false),
        pose("p00", &[10.0, 10.0, 10.0], true),
        pose("p10", &[80.0, 10.0, 10.0], true),
        pose("p01", &[10.0, 80.0, 10.0], true),
        pose("p11", &[80.0, 80.0, 10.0], true),
    ];
    project_of(dofs, poses, extrapolation)
}

#[test]
fn the_demo_agrees_inside_and_outside() {
    let project = demo_project().unwrap().project;
    agree(&project, 500, 1);
}

#[test]
fn the_demo_with_fade_agrees() {
    let mut project = demo_project().unwrap().project;
    project.regions[0].settings.extrapolation = ExtrapolationSetting::Fade { radius: 0.3 };
    agree(&project, 500, 2);
}

#[test]
fn a_flat_co_spherical_region_agrees() {
    let setup = agree(&flat_square(ExtrapolationSetting::Clamp), 500, 3);
    let json = export_region(&flat_square(ExtrapolationSetting::Clamp), 0).unwrap();
    assert_eq!(json.working_frame.basis.len(), 2, "rank 2 in 3 DOFs");
    assert_eq!(
        json.vertices.len(),
        6,
        "five samples and the square's centroid"
    );
    assert_eq!(json.vertices[5].members, [1, 2, 3, 4]);
    assert_eq!(setup.shapes.len(), 4);
}

#[test]
fn a_flat_co_spherical_region_with_fade_agrees() {
    agree(
        &flat_square(ExtrapolationSetting::Fade { radius: 0.25 }),
        500,
        4,
    );
}

#[test]
fn a_tilted_plane_agrees() {
    // Every pose has c = a: the samples span a plane that no DOF axis is normal to.
    let dofs = vec![
        dof("a", Channel::RotateX, 0.0, 90.0),
        dof("b", Channel::RotateY, 0.0, 90.0),
        dof("c", Channel::RotateZ, 0.0, 90.0),
    ];
    let poses = vec![
        pose("rest", &[0.0, 0.0, 0.0], false),
        pose("x", &[90.0, 0.0, 90.0], true),
        pose("y", &[0.0, 90.0, 0.0], true),
        pose("xy", &[90.0, 90.0, 90.0], true),
        pose("half", &[45.0, 120.0, 45.0], true),
    ];
    let project = project_of(dofs, poses, ExtrapolationSetting::Fade { radius: 0.5 });
    let setup = export_region(&project, 0).unwrap();
    assert_eq!(setup.working_frame.basis.len(), 2);
    agree(&project, 500, 5);
}

#[test]
fn radial_extrapolation_agrees() {
    // The rest pose inside an octahedron of ±90° poses, with a few combination poses.
    let dofs = vec![
        dof("a", Channel::SwingY, -90.0, 90.0),
        dof("b", Channel::SwingZ, -90.0, 90.0),
        dof("c", Channel::TwistX, -90.0, 90.0),
    ];
    let mut poses = vec![pose("rest", &[0.0, 0.0, 0.0], false)];
    for (i, axis) in ["a", "b", "c"].iter().enumerate() {
        for (sign, tag) in [(1.0, "p"), (-1.0, "m")] {
            let mut v = [0.0; 3];
            v[i] = 90.0 * sign;
            poses.push(pose(&format!("{axis}{tag}"), &v, true));
        }
    }
    poses.push(pose("ab", &[60.0, 60.0, 0.0], true));
    poses.push(pose("bc", &[0.0, -60.0, 60.0], true));
    let project = project_of(dofs, poses, ExtrapolationSetting::Radial);
    agree(&project, 500, 6);
}

#[test]
fn segments_and_single_poses_agree() {
    let dofs = vec![
        dof("a", Channel::RotateX, 0.0, 90.0),
        dof("b", Channel::RotateY, 0.0, 90.0),
    ];
    let segment = vec![
        pose("rest", &[0.0, 0.0], false),
        pose("far", &[90.0, 45.0], true),
    ];
    agree(
        &project_of(dofs.clone(), segment.clone(), ExtrapolationSetting::Clamp),
        200,
        7,
    );
    agree(
        &project_of(
            dofs.clone(),
            segment,
            ExtrapolationSetting::Fade { radius: 0.2 },
        ),
        200,
        8,
    );
    let single = vec![pose("rest", &[30.0, 30.0], false)];
    let setup = agree(
        &project_of(dofs, single, ExtrapolationSetting::Fade { radius: 0.2 }),
        50,
        9,
    );
    assert!(setup.shapes.is_empty());
}

#[test]
fn disabled_poses_are_left_out() {
    let mut project = demo_project().unwrap().project;
    project.regions[0].poses[2].enabled = false;
    let setup = export_region(&project, 0).unwrap();
    assert_eq!(setup.samples.len(), project.regions[0].poses.len() - 1);
    assert!(setup.samples.iter().all(|s| s.name != "elbow_145"));
    assert!(
        setup.shapes.contains(&"arm/elbow_145".to_owned()),
        "a disabled pose's shape stays a column (always 0)"
    );
    agree(&project, 300, 10);
}
