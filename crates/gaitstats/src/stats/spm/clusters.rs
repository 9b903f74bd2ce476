//! Supra-threshold clusters of an SPM{t}, as spm1d 0.4 (`_SPM._cluster_geom` with
//! `interp=True`, non-circular fields) forms them.
//!
//! Nodes with `t ≥ u` (or `−t ≥ u` for a negative cluster) form runs. Each end of a
//! run that is not an end of the field is moved outwards to where the straight line
//! between the last supra- and the first sub-threshold node crosses `u` (similar
//! triangles); an end at 0 or at the last node stays there. The extent is the
//! distance between the two ends, in nodes, so a single supra-threshold node inside
//! the field has an extent below one and a cluster touching an end is not
//! extended beyond it. The cluster's height `h` is the smallest `±t` over its
//! points including the interpolated ends (so `h = u` unless the cluster spans the
//! whole field).

/// One supra-threshold cluster in node units (node i of Q lies at `100·i/(Q − 1)` %).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RawCluster {
    /// +1 for t ≥ u, −1 for t ≤ −u.
    pub sign: i8,
    /// Positions of the cluster's points (interpolated ends included), nodes.
    pub x: Vec<f64>,
    /// t at those points (signed; ±u at interpolated ends).
    pub z: Vec<f64>,
    /// Number of field nodes in the cluster (interpolated ends not counted).
    pub nodes: usize,
}

impl RawCluster {
    pub fn start(&self) -> f64 {
        self.x[0]
    }
    pub fn end(&self) -> f64 {
        self.x[self.x.len() - 1]
    }
    pub fn extent(&self) -> f64 {
        self.end() - self.start()
    }
    /// min(±t) over the points.
    pub fn height(&self) -> f64 {
        let s = f64::from(self.sign);
        self.z.iter().map(|z| s * z).fold(f64::INFINITY, f64::min)
    }
    /// spm1d's centroid abscissa `Σ x z / Σ z` (used to order clusters).
    fn centroid(&self) -> f64 {
        let num: f64 = self.x.iter().zip(&self.z).map(|(x, z)| x * z).sum();
        let den: f64 = self.z.iter().sum();
        num / den
    }
}

/// The clusters of `t` above `u` (and below `−u` when `negative` too), left to right
/// by centroid when both signs are looked for.
pub(crate) fn clusters(t: &[f64], u: f64, negative: bool) -> Vec<RawCluster> {
    let mut out = signed(t, u, 1);
    if negative {
        out.extend(signed(t, u, -1));
        if out.len() > 1 {
            out.sort_by(|a, b| a.centroid().total_cmp(&b.centroid()));
        }
    }
    out
}

fn signed(t: &[f64], u: f64, sign: i8) -> Vec<RawCluster> {
    let s = f64::from(sign);
    let q = t.len();
    let z: Vec<f64> = t.iter().map(|v| s * v).collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < q {
        if z[i] < u {
            i += 1;
            continue;
        }
        let first = i;
        while i < q && z[i] >= u {
            i += 1;
        }
        let last = i - 1;
        let mut xs: Vec<f64> = (first..=last).map(|k| k as f64).collect();
        let mut zs: Vec<f64> = z[first..=last].to_vec();
        if first > 0 {
            let (z0, z1) = (z[first - 1], z[first]);
            let dx = (z1 - u) / (z1 - z0);
            xs.insert(0, first as f64 - dx);
            zs.insert(0, u);
        }
        if last < q - 1 {
            let (z0, z1) = (z[last], z[last + 1]);
            let dx = (z0 - u) / (z0 - z1);
            xs.push(last as f64 + dx);
            zs.push(u);
        }
        out.push(RawCluster {
            sign,
            x: xs,
            z: zs.into_iter().map(|v| s * v).collect(),
            nodes: last - first + 1,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn interpolates_inner_ends_and_keeps_field_ends() {
        let t = [3.0, 2.5, 1.0, 0.0, 2.0, -4.0, -1.0];
        let c = clusters(&t, 2.0, true);
        assert_eq!(c.len(), 3);
        // 0..=1 touches 0; right end between 2.5 (node 1) and 1.0 (node 2): 1 + 0.5/1.5.
        assert_eq!(c[0].start(), 0.0);
        assert_relative_eq!(c[0].end(), 1.0 + 1.0 / 3.0, max_relative = 1e-15);
        assert_eq!(c[0].nodes, 2);
        // Node 4 equals u: a zero-width left end, right end at once (z drops to -4).
        assert_eq!(c[1].sign, 1);
        assert_eq!(c[1].start(), 4.0);
        assert_eq!(c[1].end(), 4.0);
        // Negative cluster at node 5, between 2.0 → −4 (crossing −2 at 4 + 4/6) and −1.
        assert_eq!(c[2].sign, -1);
        assert_relative_eq!(c[2].start(), 5.0 - 2.0 / 6.0, max_relative = 1e-15);
        assert_relative_eq!(c[2].end(), 5.0 + 2.0 / 3.0, max_relative = 1e-15);
        assert_eq!(c[2].height(), 2.0);
    }

    #[test]
    fn whole_field_has_its_minimum_as_height() {
        let c = clusters(&[3.0, 4.0, 5.0], 2.0, false);
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].start(), c[0].end(), c[0].height()), (0.0, 2.0, 3.0));
    }
}
