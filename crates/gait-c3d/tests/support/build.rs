//! Builds small Intel C3D files in memory for tests: a Plug-in Gait-like capture (the
//! outputs import-c3d needs, both sides), gait events, analog channels, and any group or
//! parameter a test wants to add, drop or break. Written from the C3D format as the C3D
//! User Guide gives it (header words, parameter records, float data).
//!
//! Shared by crates/gait-c3d/tests/bounded.rs and crates/gaitkit/tests/cli/import_c3d.rs (`#[path]`).

#![allow(dead_code)]

/// A parameter value.
#[derive(Clone, Debug)]
pub enum Val {
    Ints(Vec<i16>),
    Floats(Vec<f32>),
    /// Floats of dims [2, count] (as `EVENT:TIMES`: minutes, seconds).
    Pairs(Vec<f32>),
    /// Strings padded to a common width: dims [width, count].
    Strs(Vec<String>),
    /// One character string (dims [len]).
    Str(String),
    /// A record body as stored: type byte, dimensions, data bytes (for malformed ones).
    Raw {
        kind: i8,
        dims: Vec<u8>,
        data: Vec<u8>,
    },
}

/// A parameter: group, name, value.
#[derive(Clone, Debug)]
pub struct Param {
    pub group: String,
    pub name: String,
    pub value: Val,
}

/// What the file holds.
#[derive(Clone, Debug)]
pub struct Spec {
    pub labels: Vec<String>,
    pub frames: usize,
    pub rate: f32,
    pub first_frame: u16,
    /// Analog channels and samples per point frame.
    pub analog_channels: usize,
    pub analog_per_frame: usize,
    /// (context, label, time s) of every event.
    pub events: Vec<(String, String, f32)>,
    /// Extra parameters (a group is created when first named).
    pub extra: Vec<Param>,
    /// Parameters to leave out, `GROUP:NAME`.
    pub drop: Vec<String>,
    /// Parameters whose value replaces the built one, `GROUP:NAME`.
    pub replace: Vec<Param>,
    /// Header words (1-based) overwritten after building, with their value.
    pub header_words: Vec<(usize, u16)>,
}

/// The Plug-in Gait outputs import-c3d reads, both sides.
pub fn pig_labels() -> Vec<String> {
    let mut v = Vec::new();
    for side in ["L", "R"] {
        for o in [
            "PelvisAngles",
            "HipAngles",
            "KneeAngles",
            "AnkleAngles",
            "FootProgressAngles",
            "AnkleMoment",
            "AnklePower",
        ] {
            v.push(format!("{side}{o}"));
        }
    }
    v
}

/// `n` alternating events per side over the capture: each side strikes every
/// `stride_s` seconds and lifts off 60 % of the stride later; the right side half a
/// stride after the left. Events are returned interleaved in time order.
pub fn gait_events(
    strides_per_side: usize,
    stride_s: f32,
    start_s: f32,
) -> Vec<(String, String, f32)> {
    let mut v = Vec::new();
    for k in 0..=strides_per_side {
        for (side, offset) in [("Left", 0.0f32), ("Right", 0.5f32)] {
            let t = start_s + (k as f32 + offset) * stride_s;
            v.push((side.to_owned(), "Foot Strike".to_owned(), t));
            if k < strides_per_side {
                v.push((side.to_owned(), "Foot Off".to_owned(), t + 0.6 * stride_s));
            }
        }
    }
    v.sort_by(|a, b| a.2.total_cmp(&b.2));
    v
}

impl Spec {
    /// A capture of `frames` frames at 100 Hz with the Plug-in Gait outputs, two analog
    /// channels at 10 samples per frame, and no events.
    pub fn pig(frames: usize) -> Spec {
        Spec {
            labels: pig_labels(),
            frames,
            rate: 100.0,
            first_frame: 1,
            analog_channels: 2,
            analog_per_frame: 10,
            events: Vec::new(),
            extra: Vec::new(),
            drop: Vec::new(),
            replace: Vec::new(),
            header_words: Vec::new(),
        }
    }

    fn params(&self) -> Vec<Param> {
        let p = |g: &str, n: &str, value: Val| Param {
            group: g.into(),
            name: n.into(),
            value,
        };
        let n_ev = self.events.len();
        let mut times = Vec::with_capacity(2 * n_ev);
        for e in &self.events {
            times.push(0.0);
            times.push(e.2);
        }
        let mut v = vec![
            p("POINT", "USED", Val::Ints(vec![self.labels.len() as i16])),
            p("POINT", "SCALE", Val::Floats(vec![-1.0])),
            p("POINT", "RATE", Val::Floats(vec![self.rate])),
            p(
                "POINT",
                "FRAMES",
                Val::Ints(vec![self.frames as u16 as i16]),
            ),
            p("POINT", "LABELS", Val::Strs(self.labels.clone())),
            p("POINT", "MOMENT_UNITS", Val::Str("Nmm".into())),
            p(
                "ANALOG",
                "USED",
                Val::Ints(vec![self.analog_channels as i16]),
            ),
            p(
                "ANALOG",
                "RATE",
                Val::Floats(vec![self.rate * self.analog_per_frame as f32]),
            ),
            p(
                "ANALOG",
                "LABELS",
                Val::Strs(
                    (1..=self.analog_channels)
                        .map(|i| format!("EMG{i}"))
                        .collect(),
                ),
            ),
            p(
                "ANALOG",
                "UNITS",
                Val::Strs(vec!["V".to_owned(); self.analog_channels]),
            ),
            p(
                "ANALOG",
                "SCALE",
                Val::Floats(vec![1.0; self.analog_channels]),
            ),
            p("ANALOG", "OFFSET", Val::Ints(vec![0; self.analog_channels])),
            p("ANALOG", "GEN_SCALE", Val::Floats(vec![1.0])),
            p("TRIAL", "DATE", Val::Ints(vec![2024, 5, 1])),
            p("SUBJECTS", "NAMES", Val::Strs(vec!["Synthetic".into()])),
            p("EVENT", "USED", Val::Ints(vec![n_ev as i16])),
            p(
                "EVENT",
                "CONTEXTS",
                Val::Strs(self.events.iter().map(|e| e.0.clone()).collect()),
            ),
            p(
                "EVENT",
                "LABELS",
                Val::Strs(self.events.iter().map(|e| e.1.clone()).collect()),
            ),
            p("EVENT", "TIMES", Val::Pairs(times)),
            p("FORCE_PLATFORM", "USED", Val::Ints(vec![1])),
            p("FORCE_PLATFORM", "TYPE", Val::Ints(vec![2])),
            p("FORCE_PLATFORM", "ZERO", Val::Ints(vec![1, 10])),
            p("FORCE_PLATFORM", "CORNERS", Val::Floats(vec![0.0; 12])),
            p("FORCE_PLATFORM", "ORIGIN", Val::Floats(vec![0.0; 3])),
            p(
                "FORCE_PLATFORM",
                "CHANNEL",
                Val::Ints(vec![1, 2, 1, 2, 1, 2]),
            ),
        ];
        v.retain(|x| !self.drop.contains(&format!("{}:{}", x.group, x.name)));
        for r in &self.replace {
            if let Some(x) = v
                .iter_mut()
                .find(|x| x.group == r.group && x.name == r.name)
            {
                x.value = r.value.clone();
            }
        }
        v.extend(self.extra.iter().cloned());
        v
    }

    /// The file's bytes.
    pub fn build(&self) -> Vec<u8> {
        let params = self.params();
        let mut groups: Vec<String> = Vec::new();
        for p in &params {
            if !groups.contains(&p.group) {
                groups.push(p.group.clone());
            }
        }
        // Parameter section records.
        let mut sec: Vec<u8> = vec![1, 0x50, 0, 84];
        let record = |sec: &mut Vec<u8>, id: i8, name: &str, body: &[u8]| {
            sec.push(name.len() as u8);
            sec.push(id as u8);
            sec.extend_from_slice(name.as_bytes());
            let next = (2 + body.len() + 1) as u16; // body + empty description
            sec.extend_from_slice(&next.to_le_bytes());
            sec.extend_from_slice(body);
            sec.push(0); // description length
        };
        for (i, g) in groups.iter().enumerate() {
            record(&mut sec, -((i + 1) as i8), g, &[]);
        }
        for p in &params {
            let gid = groups.iter().position(|g| *g == p.group).unwrap() as i8 + 1;
            let mut body = Vec::new();
            match &p.value {
                Val::Ints(v) => {
                    body.push(2);
                    body.push(1);
                    body.push(v.len() as u8);
                    for x in v {
                        body.extend_from_slice(&x.to_le_bytes());
                    }
                }
                Val::Floats(v) => {
                    body.push(4);
                    body.push(1);
                    body.push(v.len() as u8);
                    for x in v {
                        body.extend_from_slice(&x.to_le_bytes());
                    }
                }
                Val::Pairs(v) => {
                    body.push(4);
                    body.push(2);
                    body.push(2);
                    body.push((v.len() / 2) as u8);
                    for x in v {
                        body.extend_from_slice(&x.to_le_bytes());
                    }
                }
                Val::Raw { kind, dims, data } => {
                    body.push(*kind as u8);
                    body.push(dims.len() as u8);
                    body.extend_from_slice(dims);
                    body.extend_from_slice(data);
                }
                Val::Strs(v) => {
                    let w = v.iter().map(String::len).max().unwrap_or(0).max(1);
                    body.push(0xFF); // -1: character
                    body.push(2);
                    body.push(w as u8);
                    body.push(v.len() as u8);
                    for s in v {
                        let mut b = s.as_bytes().to_vec();
                        b.resize(w, b' ');
                        body.extend_from_slice(&b);
                    }
                }
                Val::Str(s) => {
                    body.push(0xFF);
                    body.push(1);
                    body.push(s.len() as u8);
                    body.extend_from_slice(s.as_bytes());
                }
            }
            record(&mut sec, gid, &p.name, &body);
        }
        sec.extend_from_slice(&[0, 0]); // end of the section
        let pblocks = sec.len().div_ceil(512);
        sec[2] = pblocks as u8;
        sec.resize(pblocks * 512, 0);
        let data_block = 2 + pblocks;
        // Header.
        let mut h = vec![0u8; 512];
        let mut word = |w: usize, v: u16| h[2 * (w - 1)..2 * w].copy_from_slice(&v.to_le_bytes());
        word(1, 0x5002);
        word(2, self.labels.len() as u16);
        word(3, (self.analog_channels * self.analog_per_frame) as u16);
        word(4, self.first_frame);
        word(
            5,
            (usize::from(self.first_frame) + self.frames).saturating_sub(1) as u16,
        );
        word(6, 10);
        word(9, data_block as u16);
        word(10, self.analog_per_frame as u16);
        word(150, 0x3039);
        h[12..16].copy_from_slice(&(-1.0f32).to_le_bytes());
        h[20..24].copy_from_slice(&self.rate.to_le_bytes());
        for &(w, v) in &self.header_words {
            h[2 * (w - 1)..2 * w].copy_from_slice(&v.to_le_bytes());
        }
        // Data: float points (x, y, z, residual 0) and float analogs.
        let mut data = Vec::new();
        for f in 0..self.frames {
            let t = f as f32 / self.rate;
            for (i, _) in self.labels.iter().enumerate() {
                let base = 10.0 + i as f32;
                for c in 0..3 {
                    let v =
                        base + (c as f32 + 1.0) * (2.0 * std::f32::consts::PI * t + c as f32).sin();
                    data.extend_from_slice(&v.to_le_bytes());
                }
                data.extend_from_slice(&0.0f32.to_le_bytes());
            }
            for s in 0..self.analog_per_frame {
                for c in 0..self.analog_channels {
                    let v = ((f * self.analog_per_frame + s) as f32 * 0.37 + c as f32).sin() * 1e-4;
                    data.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
        let mut out = h;
        out.extend_from_slice(&sec);
        out.extend_from_slice(&data);
        out
    }
}
