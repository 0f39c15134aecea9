//! Skin weights: each vertex follows its own segment, blending smoothly into the neighbouring
//! segment across every joint it lies near.

use std::ops::Range;

use glam::Vec3;

use crate::Segment;

/// Influences kept per vertex (glTF's `JOINTS_0`/`WEIGHTS_0`).
const MAX_INFLUENCES: usize = 4;
/// Half the width of the blend slab about a joint, as a share of the thinner capsule's radius.
const BLEND_HALF_WIDTH_RADII: f32 = 0.75;

/// Where a joint blends its two segments.
struct Blend {
    parent: usize,
    child: usize,
    /// The joint, model space at rest.
    at: Vec3,
    /// Unit direction from the parent's side to the child's.
    towards_child: Vec3,
    /// Half the slab's width, metres.
    half_width: f32,
    /// Distances from the joint where its influence starts and ends fading out, metres.
    fade: (f32, f32),
}

impl Blend {
    fn new(segments: &[Segment], child: usize, parent: usize) -> Self {
        let (c, p) = (&segments[child], &segments[parent]);
        let at = c.rest_translation;
        // The mean of the directions into the joint from the parent's centre and out of it to
        // the child's: a foot's capsule starts behind its ankle, a thigh's parent centre lies
        // beside the hip, so neither direction alone separates the two sides well.
        let towards_child = ((at - p.rest_centre()).normalize_or_zero()
            + (c.rest_centre() - at).normalize_or_zero())
        .normalize_or(Vec3::Y);
        let (rc, rp) = (c.capsule.radius, p.capsule.radius);
        let half_width = BLEND_HALF_WIDTH_RADII * rc.min(rp);
        let near = rc.max(rp) + half_width;
        Self {
            parent,
            child,
            at,
            towards_child,
            half_width,
            fade: (near, 2.0 * near),
        }
    }

    /// The child's share at `p` and how strongly this joint acts there (0 far from it).
    fn child_share(&self, p: Vec3) -> (f32, f32) {
        let across = (p - self.at).dot(self.towards_child);
        let share = smoothstep(-self.half_width, self.half_width, across);
        let reach = 1.0 - smoothstep(self.fade.0, self.fade.1, p.distance(self.at));
        (share, reach)
    }
}

fn smoothstep(from: f32, to: f32, x: f32) -> f32 {
    let t = ((x - from) / (to - from)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Joints and weights of every vertex; `parts[s]` are the vertices made around segment `s`.
pub(crate) fn bind(
    segments: &[Segment],
    positions: &[Vec3],
    parts: &[Range<usize>],
) -> (Vec<[u16; 4]>, Vec<[f32; 4]>) {
    let blends: Vec<Blend> = segments
        .iter()
        .enumerate()
        .filter_map(|(c, s)| s.parent.map(|p| Blend::new(segments, c, p)))
        .collect();
    let mut joints = Vec::with_capacity(positions.len());
    let mut weights = Vec::with_capacity(positions.len());
    let mut influences: Vec<(usize, f32)> = Vec::new();
    for (own, range) in parts.iter().enumerate() {
        let touching: Vec<&Blend> = blends
            .iter()
            .filter(|b| b.child == own || b.parent == own)
            .collect();
        for &p in &positions[range.clone()] {
            influences.clear();
            for blend in &touching {
                let (share, reach) = blend.child_share(p);
                let (other, weight) = if blend.child == own {
                    (blend.parent, (1.0 - share) * reach)
                } else {
                    (blend.child, share * reach)
                };
                if weight > 0.0 {
                    influences.push((other, weight));
                }
            }
            let others: f32 = influences.iter().map(|(_, w)| w).sum();
            influences.push((own, (1.0 - others).max(0.0)));
            let (j, w) = strongest(&mut influences);
            joints.push(j);
            weights.push(w);
        }
    }
    (joints, weights)
}

/// The four largest influences, normalised to sum to 1 (the largest takes the rounding
/// rest); unused slots, and influences of weight 0, hold joint 0 with weight 0 (as glTF
/// wants them).
fn strongest(influences: &mut [(usize, f32)]) -> ([u16; 4], [f32; 4]) {
    influences.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let kept = &influences[..influences.len().min(MAX_INFLUENCES)];
    let total: f32 = kept.iter().map(|(_, w)| w).sum();
    let mut joints = [0_u16; 4];
    let mut weights = [0.0_f32; 4];
    for (slot, &(joint, weight)) in kept.iter().enumerate() {
        if slot == 0 || weight > 0.0 {
            joints[slot] = joint as u16;
            weights[slot] = weight / total;
        }
    }
    weights[0] = 1.0 - weights[1..].iter().sum::<f32>();
    (joints, weights)
}
