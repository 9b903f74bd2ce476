//! Gait cycles from the events: one side's `Foot Strike` to its next `Foot Strike`, with
//! exactly one `Foot Off` of that side strictly between them.

use crate::capture::{EventKind, GaitEvent, Side};

/// A gait cycle in stored-frame indices (0-based into the stored frames).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Cycle {
    /// The side of the cycle.
    pub side: Side,
    /// Index of the opening foot strike.
    pub start: usize,
    /// Index of the closing foot strike.
    pub end: usize,
    /// Index of the foot off inside the cycle.
    pub foot_off: usize,
    /// Capture frame number of the opening foot strike (as Nexus shows it).
    pub start_frame: i64,
    /// Capture frame number of the closing foot strike.
    pub end_frame: i64,
}

impl Cycle {
    /// Position of the foot off in the cycle (% of cycle, 0–100), at whole frames.
    pub fn foot_off_pct(&self) -> f64 {
        100.0 * (self.foot_off - self.start) as f64 / (self.end - self.start) as f64
    }
}

/// Why a pair of foot strikes gives no cycle.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[non_exhaustive]
pub enum SkipReason {
    /// No foot off of that side between the two foot strikes.
    NoFootOff,
    /// More than one foot off between them (capture frames listed).
    SeveralFootOffs(Vec<i64>),
    /// Both foot strikes at the same frame.
    ZeroLength,
    /// An event lies outside the stored frames (capture frame given).
    OutsideData(i64),
    /// A foot off at the very frame of a foot strike.
    FootOffAtStrike(i64),
    /// An angle column has a missing sample inside the cycle (column, first capture
    /// frame missing, number of frames missing).
    Gap {
        /// The angle column.
        column: &'static str,
        /// The first capture frame missing.
        frame: i64,
        /// How many frames are missing.
        missing: usize,
    },
}

impl std::fmt::Display for SkipReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SkipReason::NoFootOff => write!(f, "no foot off between the two foot strikes"),
            SkipReason::SeveralFootOffs(v) => write!(
                f,
                "{} foot offs between the two foot strikes (frames {v:?})",
                v.len()
            ),
            SkipReason::ZeroLength => write!(f, "both foot strikes at the same frame"),
            SkipReason::OutsideData(fr) => {
                write!(f, "event at frame {fr} lies outside the stored frames")
            }
            SkipReason::FootOffAtStrike(fr) => {
                write!(f, "foot off at frame {fr} coincides with a foot strike")
            }
            SkipReason::Gap {
                column,
                frame,
                missing,
            } => {
                write!(
                    f,
                    "gap in {column}: {missing} missing frame(s) from frame {frame}"
                )
            }
        }
    }
}

/// A foot-strike pair that was not turned into a cycle.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Skipped {
    /// The side of the skipped pair.
    pub side: Side,
    /// Capture frame of the opening foot strike.
    pub start_frame: i64,
    /// Capture frame of the closing foot strike.
    pub end_frame: i64,
    /// Why the pair is no cycle.
    pub reason: SkipReason,
}

/// Pairs each side's consecutive foot strikes (events need not be in time order) into
/// cycles; `frames` is the number of stored frames.
pub fn find_cycles(events: &[GaitEvent], side: Side, frames: usize) -> (Vec<Cycle>, Vec<Skipped>) {
    let of = |kind| {
        let mut v: Vec<&GaitEvent> = events
            .iter()
            .filter(|e| e.side == side && e.kind == kind)
            .collect();
        v.sort_by_key(|e| e.index);
        v
    };
    let strikes = of(EventKind::FootStrike);
    let offs = of(EventKind::FootOff);
    let inside = |e: &GaitEvent| e.index >= 0 && (e.index as usize) < frames;
    let mut cycles = Vec::new();
    let mut skipped = Vec::new();
    for pair in strikes.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let skip = |reason| Skipped {
            side,
            start_frame: a.capture_frame,
            end_frame: b.capture_frame,
            reason,
        };
        if a.index == b.index {
            skipped.push(skip(SkipReason::ZeroLength));
            continue;
        }
        if !inside(a) || !inside(b) {
            let out = if inside(a) { b } else { a };
            skipped.push(skip(SkipReason::OutsideData(out.capture_frame)));
            continue;
        }
        if let Some(o) = offs
            .iter()
            .find(|o| o.index == a.index || o.index == b.index)
        {
            skipped.push(skip(SkipReason::FootOffAtStrike(o.capture_frame)));
            continue;
        }
        let within: Vec<&&GaitEvent> = offs
            .iter()
            .filter(|o| o.index > a.index && o.index < b.index)
            .collect();
        match within.as_slice() {
            [] => skipped.push(skip(SkipReason::NoFootOff)),
            [o] => cycles.push(Cycle {
                side,
                start: a.index as usize,
                end: b.index as usize,
                foot_off: o.index as usize,
                start_frame: a.capture_frame,
                end_frame: b.capture_frame,
            }),
            many => skipped.push(skip(SkipReason::SeveralFootOffs(
                many.iter().map(|o| o.capture_frame).collect(),
            ))),
        }
    }
    (cycles, skipped)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(side: Side, kind: EventKind, index: i64) -> GaitEvent {
        GaitEvent {
            side,
            kind,
            time_s: 0.0,
            capture_frame: index + 1,
            index,
        }
    }

    #[test]
    fn pairs_out_of_order_events_and_skips_inconsistent_ones() {
        use EventKind::*;
        use Side::*;
        let e = vec![
            ev(Left, FootStrike, 50),
            ev(Left, FootOff, 30),
            ev(Left, FootStrike, 10),
            ev(Left, FootStrike, 90),
            ev(Right, FootOff, 60), // other side: ignored
            ev(Left, FootStrike, 130),
            ev(Left, FootOff, 100),
            ev(Left, FootOff, 120),
            ev(Left, FootStrike, 250),
        ];
        let (c, s) = find_cycles(&e, Left, 200);
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].start, c[0].end, c[0].foot_off), (10, 50, 30));
        approx::assert_relative_eq!(c[0].foot_off_pct(), 50.0, max_relative = 1e-15);
        let reasons: Vec<_> = s.iter().map(|s| s.reason.clone()).collect();
        assert_eq!(
            reasons,
            vec![
                SkipReason::NoFootOff,
                SkipReason::SeveralFootOffs(vec![101, 121]),
                SkipReason::OutsideData(251)
            ]
        );
    }
}
