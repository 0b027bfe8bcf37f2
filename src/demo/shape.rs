//! The demo arm's surface: a closed tube of rings along the bone axis, denser at the shoulder
//! and the elbow, from a rounded torso stub through upper arm and forearm to a hand cap.
//!
//! Rest positions are built in the shoulder's rest frame, where a point is
//! `(a, y, z)`: `a` along the bone from the shoulder joint (elbow at [`UPPER_ARM`], wrist
//! at `UPPER_ARM + FOREARM`), `(y, z)` its offset in the cross-section (world up and back).

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec3;

use super::rig::{FOREARM, UPPER_ARM};

/// Vertices per ring.
pub(crate) const RING: usize = 48;
/// Where the torso stub ends (towards the body) and its rounded cap begins.
const STUB_END: f64 = -0.12;
/// Depth of the stub's rounded cap.
const STUB_CAP: f64 = 0.035;
/// Where the tube ends and the hand cap begins.
const HAND_START: f64 = UPPER_ARM + FOREARM + 0.02;
/// Length of the hand cap.
const HAND_CAP: f64 = 0.07;
/// Rings in each cap (the pole excluded).
const CAP_RINGS: usize = 6;

/// Radius knots `(a, r)` of the tube, metres: stub flare, deltoid, biceps, elbow, forearm
/// muscles, wrist.
const PROFILE: [(f64, f64); 12] = [
    (STUB_END, 0.074),
    (-0.06, 0.068),
    (0.0, 0.058),
    (0.04, 0.056),
    (0.10, 0.050),
    (0.20, 0.045),
    (0.27, 0.041),
    (UPPER_ARM, 0.040),
    (0.33, 0.043),
    (0.40, 0.040),
    (0.48, 0.033),
    (HAND_START, 0.028),
];

/// The tube's radius at `a` (C¹ cubic Hermite through [`PROFILE`], tangents averaged from the
/// neighbouring slopes, flat at both ends).
pub(crate) fn radius(a: f64) -> f64 {
    let k = &PROFILE;
    let last = k.len() - 1;
    if a <= k[0].0 {
        return k[0].1;
    }
    if a >= k[last].0 {
        return k[last].1;
    }
    let i = k.iter().rposition(|p| p.0 <= a).unwrap_or(0).min(last - 1);
    let slope = |j: usize| (k[j + 1].1 - k[j].1) / (k[j + 1].0 - k[j].0);
    let tangent = |j: usize| {
        if j == 0 || j == last {
            0.0
        } else {
            0.5 * (slope(j - 1) + slope(j))
        }
    };
    let (a0, r0) = k[i];
    let (a1, r1) = k[i + 1];
    let width = a1 - a0;
    let t = (a - a0) / width;
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * r0
        + (t3 - 2.0 * t2 + t) * width * tangent(i)
        + (-2.0 * t3 + 3.0 * t2) * r1
        + (t3 - t2) * width * tangent(i + 1)
}

/// Ring spacing at `a`: 18 mm along the limbs, down to 6 mm at the shoulder and the elbow.
fn spacing(a: f64) -> f64 {
    let near = |centre: f64| (-((a - centre) / 0.07).powi(2)).exp();
    0.018 - 0.012 * (near(0.0) + near(UPPER_ARM)).min(1.0)
}

/// The axial stations of the tube's rings, from the stub's end to the hand's start.
fn stations() -> Vec<f64> {
    let mut marched = vec![STUB_END];
    let mut a = STUB_END;
    while a < HAND_START {
        a += spacing(a);
        marched.push(a);
    }
    // Stretch the march so that the last ring lands on HAND_START exactly.
    let scale = (HAND_START - STUB_END) / (a - STUB_END);
    marched
        .into_iter()
        .map(|m| STUB_END + (m - STUB_END) * scale)
        .collect()
}

/// One ring: centre `a`, radius `r`.
fn rings() -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    // Stub cap, from near its pole outwards.
    for k in (1..=CAP_RINGS).rev() {
        let psi = FRAC_PI_2 * k as f64 / (CAP_RINGS as f64 + 1.0);
        out.push((
            STUB_END - STUB_CAP * psi.sin(),
            radius(STUB_END) * psi.cos(),
        ));
    }
    out.extend(stations().into_iter().map(|a| (a, radius(a))));
    for k in 1..=CAP_RINGS {
        let psi = FRAC_PI_2 * k as f64 / (CAP_RINGS as f64 + 1.0);
        out.push((
            HAND_START + HAND_CAP * psi.sin(),
            radius(HAND_START) * psi.cos(),
        ));
    }
    out
}

/// The arm's rest surface in the shoulder's rest frame.
pub(crate) struct ArmSurface {
    /// Vertex positions `(a, y, z)`.
    pub positions: Vec<DVec3>,
    /// Triangle list, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// Builds the surface: the stub's pole, the rings, the hand's pole.
pub(crate) fn arm_surface() -> ArmSurface {
    let rings = rings();
    let mut positions = vec![DVec3::new(STUB_END - STUB_CAP, 0.0, 0.0)];
    for &(a, r) in &rings {
        for j in 0..RING {
            let theta = TAU * j as f64 / RING as f64;
            positions.push(DVec3::new(a, r * theta.cos(), r * theta.sin()));
        }
    }
    positions.push(DVec3::new(HAND_START + HAND_CAP, 0.0, 0.0));
    let last = (positions.len() - 1) as u32;
    let ring_start = |i: usize| (1 + i * RING) as u32;
    let ring = RING as u32;
    let mut indices = Vec::new();
    // Around +X (the bone axis) with (y, z) counter-clockwise, outward faces are (a, b, c)
    // with b the next vertex around on the same ring and c one ring further along +X.
    for j in 0..ring {
        let next = (j + 1) % ring;
        indices.extend([0, ring_start(0) + next, ring_start(0) + j]);
    }
    for i in 0..rings.len() - 1 {
        let (s0, s1) = (ring_start(i), ring_start(i + 1));
        for j in 0..ring {
            let next = (j + 1) % ring;
            indices.extend([s0 + j, s0 + next, s1 + next]);
            indices.extend([s0 + j, s1 + next, s1 + j]);
        }
    }
    let s = ring_start(rings.len() - 1);
    for j in 0..ring {
        let next = (j + 1) % ring;
        indices.extend([s + j, s + next, last]);
    }
    ArmSurface { positions, indices }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn closed_outward_tube_of_a_few_thousand_vertices() {
        let s = arm_surface();
        let n = s.positions.len();
        assert!((2000..6000).contains(&n), "{n} vertices");
        // Every edge is shared by exactly two triangles, in opposite directions: closed.
        let mut edges = std::collections::HashMap::new();
        for t in s.indices.chunks_exact(3) {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &count) in &edges {
            assert_eq!(count, 1);
            assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} open");
        }
        // Positive signed volume: outward-facing triangles.
        let volume: f64 = s
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| s.positions[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum();
        assert!(volume > 0.003 && volume < 0.01, "volume {volume}");
    }

    #[test]
    fn radius_follows_the_knots() {
        for (a, r) in PROFILE {
            assert!((radius(a) - r).abs() < 1e-12);
        }
        assert!(radius(0.15) < radius(0.05) && radius(0.15) > radius(0.25));
    }
}
