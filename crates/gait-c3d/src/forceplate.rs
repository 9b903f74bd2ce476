//! Force plates from the `FORCE_PLATFORM` group: each plate's ground reaction force,
//! centre of pressure and free moment at every analog sample, in the lab frame.
//!
//! Plates of type 2 (six channels `Fx Fy Fz Mx My Mz` about the transducer origin, in
//! the plate's axes) and type 4 (the same six channels through the plate's 6 × 6
//! `CAL_MATRIX`) are read; another type is an error naming the plate. The plate's axes
//! come from `CORNERS` as ezc3d and BTK build them: x along corner 1 − corner 2, y along
//! corner 1 − corner 4, z = x × y (pointing down, into the plate, for a plate lying
//! face up), y made orthogonal. `ORIGIN` is the transducer origin relative to the centre
//! of the plate's surface, in the plate's axes (its z, the depth of the transducer under
//! the surface, is positive with the z axis pointing down); a file storing the opposite
//! vector (z negative, the surface from the transducer) is read negated, as ezc3d does.
//!
//! With the surface at `z = −c` from the transducer (`ORIGIN = (a, b, c)`), a force `F`
//! applied at the surface point `(x, y, −c)` with a moment `Tz` about the plate's z axis
//! gives the moments `Mx = y·Fz + c·Fy`, `My = −c·Fx − x·Fz`, `Mz = x·Fy − y·Fx + Tz`, so
//!
//! ```text
//! x  = −(My + c·Fx) / Fz        y = (Mx − c·Fy) / Fz        Tz = Mz − x·Fy + y·Fx
//! ```
//!
//! and the centre of pressure is `centre + R·(x + a, y + b, 0)` in the lab (`R` the
//! plate's axes, `centre` the mean of the corners). gaitkit reports the ground's
//! reaction on the subject, which points up in stance (as OpenSim's external loads
//! and Plug-in Gait's ground reaction outputs do), and its free moment about the
//! plate's normal through the centre of pressure, `R·(0, 0, Tz)`. Vicon and AMTI store
//! that reaction (`Fz` negative under a load, the plate's z pointing down; ezc3d's
//! platform force is the same); a plate whose force along its upward normal sums to
//! less than zero over the trial stores the force on the plate instead, and its six
//! channels are negated ([`ForcePlate::reaction_sign`]).
//!
//! Units: forces in N, moments in N·m (from `ANALOG:UNITS`: `N`; `Nmm`, `N.mm`,
//! `N-mm` ÷ 1000, `Nm`, `N.m`, `N-m` kept; an empty unit is N·(`POINT:UNITS`)), lengths
//! in m (`CORNERS` and `ORIGIN` are in `POINT:UNITS`). The `ZERO` baseline range is not
//! applied (the analog values are used as stored, as by ezc3d and BTK): Nexus exports
//! zeroed data. Below [`CONTACT_THRESHOLD_N`] of vertical force the centre of pressure
//! is not defined (`None`).

use crate::error::C3dError;
use crate::reader::C3dFile;

/// The vertical reaction (N) below which a plate carries no foot: its centre of
/// pressure is undefined (the moments divided by a force that is mostly noise), and
/// the OpenSim export writes the plate's loads as zero. 20 N is the threshold gait labs
/// commonly use for foot contact on a plate (about 3 % of an adult's weight).
pub const CONTACT_THRESHOLD_N: f64 = 20.0;

/// One force plate as the `FORCE_PLATFORM` group describes it, lengths in m.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcePlate {
    /// 1-based, in the group's order.
    pub number: usize,
    /// `FORCE_PLATFORM:TYPE` (2 or 4).
    pub kind: i64,
    /// The four corners in the lab (m), as `CORNERS` lists them.
    pub corners: [[f64; 3]; 4],
    /// `ORIGIN`: the transducer origin from the surface centre, plate axes (m).
    pub origin: [f64; 3],
    /// The analog channels (0-based) of `Fx Fy Fz Mx My Mz`.
    pub channels: [usize; 6],
    /// The plate's axes in the lab: columns x, y, z (unit vectors).
    pub axes: [[f64; 3]; 3],
    /// The centre of the surface in the lab (m): the mean of the corners.
    pub centre: [f64; 3],
    /// The 6 × 6 calibration matrix (row-major) of a type-4 plate.
    pub calibration: Option<[[f64; 6]; 6]>,
    /// Factor from each channel's stored unit to N (forces) and N·m (moments).
    pub unit_factors: [f64; 6],
    /// 1 when the channels hold the ground's reaction on the subject (the force along
    /// the plate's upward normal sums to zero or more over the trial), −1 when they
    /// hold the force on the plate.
    pub reaction_sign: f64,
}

/// One plate at one analog sample, in the lab frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    /// The ground's reaction on the subject (N).
    pub force: [f64; 3],
    /// The centre of pressure (m); `None` below [`CONTACT_THRESHOLD_N`] of vertical
    /// force (along the plate's normal).
    pub cop: Option<[f64; 3]>,
    /// The reaction's free moment about the plate's normal through the centre of
    /// pressure (N·m), a vector along the normal; zero where `cop` is `None`.
    pub free_moment: [f64; 3],
}

fn bad(file: &std::path::Path, name: &str, value: String, reason: impl Into<String>) -> C3dError {
    C3dError::BadParameter {
        path: file.to_owned(),
        group: "FORCE_PLATFORM".into(),
        name: name.into(),
        value,
        reason: reason.into(),
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// Metres per `POINT:UNITS` unit (`mm`, `cm`, `m`, or spelt out: `millimeters`,
/// `meters`, `mete`; absent: mm, the C3D default).
pub fn length_factor(file: &C3dFile, path: &std::path::Path) -> Result<f64, C3dError> {
    let units = file
        .parameters
        .get("POINT", "UNITS")
        .and_then(|p| p.strings().and_then(|s| s.first().cloned()))
        .unwrap_or_else(|| "mm".into());
    // Some writers spell the unit out, or cut it to four characters (`mete`).
    let u = units.trim().to_ascii_lowercase();
    match u.as_str() {
        "mm" | "" => Ok(0.001),
        "cm" => Ok(0.01),
        "m" => Ok(1.0),
        _ if u.starts_with("milli") => Ok(0.001),
        _ if u.starts_with("centi") => Ok(0.01),
        _ if u.starts_with("met") => Ok(1.0),
        _ => Err(C3dError::BadParameter {
            path: path.to_owned(),
            group: "POINT".into(),
            name: "UNITS".into(),
            value: units.clone(),
            reason: "not a length unit gaitkit knows (mm, cm, m)".into(),
        }),
    }
}

/// The factor from a plate channel's `ANALOG:UNITS` to N (forces, `moment` false) or
/// N·m (moments).
fn unit_factor(unit: &str, moment: bool, length: f64) -> Option<f64> {
    let u: String = unit
        .trim()
        .to_ascii_lowercase()
        .chars()
        .filter(|c| !matches!(c, '.' | '-' | '*' | ' ' | '·'))
        .collect();
    match (moment, u.as_str()) {
        (false, "n" | "") => Some(1.0),
        (true, "nmm") => Some(0.001),
        (true, "ncm") => Some(0.01),
        (true, "nm") => Some(1.0),
        (true, "") => Some(length),
        _ => None,
    }
}

/// The force plates of a file (none without a `FORCE_PLATFORM` group or with `USED`
/// 0). `path` names the file in errors.
pub fn force_plates(file: &C3dFile, path: &std::path::Path) -> Result<Vec<ForcePlate>, C3dError> {
    let p = &file.parameters;
    let used = match p.get("FORCE_PLATFORM", "USED") {
        Some(u) => u.first_number().unwrap_or(0.0),
        None => return Ok(Vec::new()),
    };
    if !(0.0..=64.0).contains(&used) || used.fract() != 0.0 {
        return Err(bad(path, "USED", used.to_string(), "not a plate count"));
    }
    let n = used as usize;
    if n == 0 {
        return Ok(Vec::new());
    }
    let get = |name: &str, per: usize| -> Result<Vec<f64>, C3dError> {
        let v = p.joined_numbers("FORCE_PLATFORM", name);
        if p.get("FORCE_PLATFORM", name).is_none() {
            return Err(C3dError::MissingParameter {
                path: path.to_owned(),
                group: "FORCE_PLATFORM".into(),
                name: name.into(),
            });
        }
        if v.len() < per * n {
            return Err(bad(
                path,
                name,
                format!("{} values", v.len()),
                format!("{n} plates need {} values ({per} per plate)", per * n),
            ));
        }
        Ok(v)
    };
    let types = get("TYPE", 1)?;
    let corners = get("CORNERS", 12)?;
    let origins = get("ORIGIN", 3)?;
    let channels = get("CHANNEL", 6)?;
    let length = length_factor(file, path)?;
    let analogs = &file.analogs;
    let mut plates = Vec::with_capacity(n);
    for i in 0..n {
        let number = i + 1;
        let kind = types[i] as i64;
        if kind != 2 && kind != 4 {
            return Err(bad(
                path,
                "TYPE",
                format!("{kind} (plate {number})"),
                "plates of type 2 and 4 are read (six channels Fx Fy Fz Mx My Mz); this type is not",
            ));
        }
        let mut c = [[0.0; 3]; 4];
        for (k, corner) in c.iter_mut().enumerate() {
            for (d, v) in corner.iter_mut().enumerate() {
                *v = corners[12 * i + 3 * k + d] * length;
            }
        }
        let axes = (|| {
            let x = unit(sub(c[0], c[1]))?;
            let y0 = sub(c[0], c[3]);
            let z = unit(cross(x, y0))?;
            let y = cross(z, x);
            Some([x, y, z])
        })()
        .ok_or_else(|| {
            bad(
                path,
                "CORNERS",
                format!("plate {number}: {c:?} m"),
                "the corners do not span a plane",
            )
        })?;
        let centre = [0, 1, 2].map(|d| c.iter().map(|k| k[d]).sum::<f64>() / 4.0);
        // Writers disagree on the vector's direction: Vicon stores the transducer from
        // the surface (z > 0, the transducer below it), the C3D manual's AMTI example
        // the surface from the transducer (z < 0). The transducer is below the
        // surface either way, so a negative z is the other direction (as ezc3d reads it).
        let flip = if origins[3 * i + 2] < 0.0 { -1.0 } else { 1.0 };
        let origin = [0, 1, 2].map(|d| flip * origins[3 * i + d] * length);
        let mut ch = [0usize; 6];
        let mut unit_factors = [1.0; 6];
        for k in 0..6 {
            let v = channels[6 * i + k];
            if v < 1.0 || v.fract() != 0.0 || v as usize > analogs.count {
                return Err(bad(
                    path,
                    "CHANNEL",
                    format!("{v} (plate {number}, channel {})", k + 1),
                    format!("not one of the {} analog channels", analogs.count),
                ));
            }
            ch[k] = v as usize - 1;
            let u = analogs.units.get(ch[k]).cloned().unwrap_or_default();
            unit_factors[k] =
                unit_factor(&u, k >= 3, length).ok_or_else(|| C3dError::BadParameter {
                    path: path.to_owned(),
                    group: "ANALOG".into(),
                    name: "UNITS".into(),
                    value: format!("{u:?} (channel {}, plate {number})", ch[k] + 1),
                    reason: if k >= 3 {
                        "a moment channel's unit must be Nmm, Ncm or Nm".into()
                    } else {
                        "a force channel's unit must be N".into()
                    },
                })?;
        }
        let calibration = if kind == 4 {
            let m = p.joined_numbers("FORCE_PLATFORM", "CAL_MATRIX");
            if m.len() < 36 * n {
                return Err(bad(
                    path,
                    "CAL_MATRIX",
                    format!("{} values", m.len()),
                    format!(
                        "a type-4 plate needs a 6 × 6 matrix per plate ({} values)",
                        36 * n
                    ),
                ));
            }
            // Stored first index fastest: element (row r, column k) at r + 6k.
            let mut cal = [[0.0; 6]; 6];
            for (r, row) in cal.iter_mut().enumerate() {
                for (k, v) in row.iter_mut().enumerate() {
                    *v = m[36 * i + r + 6 * k];
                }
            }
            Some(cal)
        } else {
            None
        };
        plates.push(ForcePlate {
            number,
            kind,
            corners: c,
            origin,
            channels: ch,
            axes,
            centre,
            calibration,
            unit_factors,
            reaction_sign: 1.0,
        });
    }
    for plate in &mut plates {
        // Along the upward normal −z: the sum of −Fz.
        let up: f64 = (0..analogs.samples())
            .filter_map(|s| plate.channels_at(file, s))
            .map(|c| -c[2])
            .filter(|v| v.is_finite())
            .sum();
        if up < 0.0 {
            plate.reaction_sign = -1.0;
        }
    }
    Ok(plates)
}

impl ForcePlate {
    /// The six channels at analog sample `s` in N and N·m (a type-4 plate's through its
    /// calibration matrix), times [`ForcePlate::reaction_sign`]; `None` past the
    /// samples.
    pub fn channels_at(&self, file: &C3dFile, s: usize) -> Option<[f64; 6]> {
        let mut raw = [0.0; 6];
        for (k, v) in raw.iter_mut().enumerate() {
            *v = file.analogs.get(s, self.channels[k])?;
        }
        if let Some(cal) = &self.calibration {
            let r = raw;
            for (k, v) in raw.iter_mut().enumerate() {
                *v = (0..6).map(|j| cal[k][j] * r[j]).sum();
            }
        }
        for (v, f) in raw.iter_mut().zip(self.unit_factors) {
            *v *= f * self.reaction_sign;
        }
        Some(raw)
    }

    fn to_lab(&self, v: [f64; 3]) -> [f64; 3] {
        let a = &self.axes;
        [0, 1, 2].map(|d| a[0][d] * v[0] + a[1][d] * v[1] + a[2][d] * v[2])
    }

    /// The plate's reaction, centre of pressure and free moment at analog sample `s`.
    pub fn wrench(&self, file: &C3dFile, s: usize) -> Option<Wrench> {
        let [fx, fy, fz, mx, my, mz] = self.channels_at(file, s)?;
        let [a, b, c] = self.origin;
        let reaction = self.to_lab([fx, fy, fz]);
        // The vertical of the plate: the reaction along the plate's upward normal (−z).
        if fz.abs() < CONTACT_THRESHOLD_N || !fz.is_finite() {
            return Some(Wrench {
                force: reaction,
                cop: None,
                free_moment: [0.0; 3],
            });
        }
        let x = -(my + c * fx) / fz;
        let y = (mx - c * fy) / fz;
        let tz = mz - x * fy + y * fx;
        let local = self.to_lab([x + a, y + b, 0.0]);
        let cop = [0, 1, 2].map(|d| self.centre[d] + local[d]);
        Some(Wrench {
            force: reaction,
            cop: Some(cop),
            free_moment: self.to_lab([0.0, 0.0, tz]),
        })
    }
}
