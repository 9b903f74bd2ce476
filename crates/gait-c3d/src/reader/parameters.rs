//! The parameter section: groups and their parameters, read record by record, with
//! what real writers get wrong tolerated as warnings.

use std::path::Path;

use crate::error::C3dError;

use super::{text, Bytes, Header, Processor, Warning, BLOCK};

/// The value of one parameter.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Value {
    /// Character data, split into strings along the first dimension (NUL bytes dropped,
    /// trailing blanks trimmed).
    Text(Vec<String>),
    /// Bytes (signed, as ezc3d and BTK read them).
    Bytes(Vec<i8>),
    /// 16-bit integers.
    Ints(Vec<i16>),
    /// 32-bit floats.
    Floats(Vec<f32>),
}

/// One parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The name as stored (trailing blanks and NULs trimmed).
    pub name: String,
    /// The description as stored.
    pub description: String,
    /// Whether the record marks the parameter locked (a negative name length).
    pub locked: bool,
    /// The dimensions as stored (empty: a scalar).
    pub dims: Vec<usize>,
    /// The value.
    pub value: Value,
    /// Byte offset of the record in the file.
    pub offset: usize,
}

impl Parameter {
    /// The data type as C3D codes it: -1 char, 1 byte, 2 integer, 4 float.
    pub fn kind(&self) -> i8 {
        match self.value {
            Value::Text(_) => -1,
            Value::Bytes(_) => 1,
            Value::Ints(_) => 2,
            Value::Floats(_) => 4,
        }
    }

    /// The value as numbers (integers, bytes and floats alike).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match &self.value {
            Value::Ints(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Bytes(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Floats(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Text(_) => None,
        }
    }

    /// The first number, if any.
    pub fn first_number(&self) -> Option<f64> {
        self.numbers().and_then(|v| v.first().copied())
    }

    /// The value as strings (character parameters only).
    pub fn strings(&self) -> Option<&[String]> {
        match &self.value {
            Value::Text(v) => Some(v),
            _ => None,
        }
    }

    /// A short rendering for error messages.
    pub fn describe(&self) -> String {
        let s = match &self.value {
            Value::Text(v) => format!("{v:?}"),
            Value::Bytes(v) => format!("{v:?}"),
            Value::Ints(v) => format!("{v:?}"),
            Value::Floats(v) => format!("{v:?}"),
        };
        if s.chars().count() > 120 {
            format!("{}…", s.chars().take(120).collect::<String>())
        } else {
            s
        }
    }
}

/// One group with its parameters, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The group id (positive; its parameters carry it negated).
    pub id: u8,
    /// The name as stored (trailing blanks and NULs trimmed).
    pub name: String,
    /// The description as stored.
    pub description: String,
    /// Whether the record marks the group locked.
    pub locked: bool,
    /// Its parameters, in file order.
    pub parameters: Vec<Parameter>,
}

/// The parameter section: the groups in file order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParameterSection {
    /// The groups, in file order.
    pub groups: Vec<Group>,
}

pub(super) fn same_name(a: &str, b: &str) -> bool {
    a.trim().eq_ignore_ascii_case(b.trim())
}

impl ParameterSection {
    /// A group by name (case-insensitive, surrounding blanks ignored).
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| same_name(&g.name, name))
    }

    /// A parameter by group and name (case-insensitive, surrounding blanks ignored).
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.group(group)?
            .parameters
            .iter()
            .find(|p| same_name(&p.name, name))
    }

    /// The strings of `GROUP:NAME`, `GROUP:NAME2`, `GROUP:NAME3`, … joined (as writers
    /// split lists longer than 255 entries).
    pub fn joined_strings(&self, group: &str, name: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut k = 1;
        while let Some(p) = self.get(group, &suffixed(name, k)) {
            out.extend(p.strings().unwrap_or_default().iter().cloned());
            k += 1;
        }
        out
    }

    /// The numbers of `GROUP:NAME`, `GROUP:NAME2`, … joined.
    pub fn joined_numbers(&self, group: &str, name: &str) -> Vec<f64> {
        let mut out = Vec::new();
        let mut k = 1;
        while let Some(p) = self.get(group, &suffixed(name, k)) {
            out.extend(p.numbers().unwrap_or_default());
            k += 1;
        }
        out
    }
}

pub(super) fn suffixed(name: &str, k: usize) -> String {
    if k == 1 {
        name.to_owned()
    } else {
        format!("{name}{k}")
    }
}

struct Pending {
    gid: u8,
    param: Parameter,
}

pub(super) fn read_parameters(
    path: &Path,
    bytes: &[u8],
    header: &Header,
    processor: Processor,
    warnings: &mut Vec<Warning>,
) -> Result<ParameterSection, C3dError> {
    let r = Bytes {
        path,
        b: bytes,
        p: processor,
    };
    let pstart = (header.parameter_block - 1) * BLOCK;
    let nblocks = bytes[pstart + 2] as usize;
    let declared_end = pstart + nblocks * BLOCK;
    let data_start = header.data_block.saturating_sub(1) * BLOCK;
    // The records may run past the declared block count (warned) but not past the file.
    let limit = bytes.len();
    let mut groups: Vec<Group> = Vec::new();
    let mut pending: Vec<Pending> = Vec::new();
    let mut pos = pstart + 4;
    let mut past_declared = false;
    let mut warn = |offset: usize, message: String| {
        warnings.push(Warning {
            offset: Some(offset),
            message,
        })
    };
    loop {
        let (Some(len_byte), Some(id_byte)) = (r.u8(pos), r.u8(pos + 1)) else {
            warn(
                pos,
                "the file ends inside the parameter section (no terminating record)".into(),
            );
            break;
        };
        let nl = len_byte as i8;
        if nl == 0 {
            break;
        }
        if !past_declared && pos >= declared_end {
            past_declared = true;
            warn(
                pos,
                format!(
                    "parameter records continue past the {nblocks} block(s) the section declares (byte {declared_end})"
                ),
            );
        }
        let id = id_byte as i8;
        let name_len = nl.unsigned_abs() as usize;
        let name_start = pos + 2;
        let offset_pos = name_start + name_len;
        if offset_pos + 2 > limit {
            return Err(r.bad(
                pos,
                format!("record name of {name_len} bytes runs past the end of the file"),
            ));
        }
        let name = text(&bytes[name_start..offset_pos]);
        let next = r.u16(offset_pos).unwrap_or(0);
        let next_pos = (next != 0).then_some(offset_pos + usize::from(next));
        let body = offset_pos + 2;
        let record_end = next_pos.unwrap_or(limit).min(limit);
        let seq_end = if id < 0 {
            let gid = id.unsigned_abs();
            let (description, end) = description(&r, body, record_end, &name)?;
            if let Some(g) = groups.iter_mut().find(|g| g.id == gid) {
                warn(
                    pos,
                    format!(
                        "group id {gid} defined twice ({} and {name}); the second kept",
                        g.name
                    ),
                );
                g.name = name;
                g.description = description;
                g.locked = nl < 0;
            } else {
                groups.push(Group {
                    id: gid,
                    name,
                    description,
                    locked: nl < 0,
                    parameters: Vec::new(),
                });
            }
            end
        } else if id > 0 {
            let (param, end) = parameter(&r, pos, body, record_end, name, nl < 0)?;
            pending.push(Pending {
                gid: id as u8,
                param,
            });
            end
        } else {
            warn(pos, format!("record {name:?} has group id 0: skipped"));
            body
        };
        let Some(np) = next_pos else { break };
        if np != seq_end {
            if np < seq_end {
                return Err(r.bad(
                    offset_pos,
                    format!(
                        "record {:?}: its offset to the next record ({next}) points inside its own contents, which end at byte {seq_end}",
                        text(&bytes[name_start..offset_pos])
                    ),
                ));
            }
            // A gap between records: follow the offset, as the standard says.
            if np < limit && np < data_start.max(declared_end) {
                warn(
                    offset_pos,
                    format!("{} unused byte(s) after a record; the next record is read at byte {np}, where the offset points", np - seq_end),
                );
            }
        }
        if np >= limit || (np >= declared_end && np >= data_start) {
            warn(
                offset_pos,
                format!("the last record's offset points to byte {np}, past the parameter section; the section ends there"),
            );
            break;
        }
        pos = np;
    }
    for Pending { gid, param } in pending {
        match groups.iter_mut().find(|g| g.id == gid) {
            Some(g) => {
                if let Some(old) = g.parameters.iter_mut().find(|p| p.name == param.name) {
                    warn(
                        param.offset,
                        format!(
                            "parameter {}:{} stored twice; the second kept",
                            g.name, param.name
                        ),
                    );
                    *old = param;
                } else {
                    g.parameters.push(param);
                }
            }
            None => warn(
                param.offset,
                format!(
                    "parameter {} belongs to group id {gid}, which the file does not define: skipped",
                    param.name
                ),
            ),
        }
    }
    if groups.is_empty() {
        warnings.push(Warning {
            offset: Some(pstart),
            message: format!(
                "the parameter section ({nblocks} block(s)) holds no group: counts, scale and rate taken from the header"
            ),
        });
    }
    Ok(ParameterSection { groups })
}

/// A description (length byte + text) at `at`; returns it and the byte after it.
fn description(
    r: &Bytes<'_>,
    at: usize,
    record_end: usize,
    name: &str,
) -> Result<(String, usize), C3dError> {
    let Some(n) = r.u8(at) else {
        return Err(r.bad(
            at,
            format!("record {name:?}: the file ends before its description"),
        ));
    };
    let end = at + 1 + n as usize;
    // A description running past the next record is cut there (writers pad with garbage).
    let cut = end.min(record_end.max(at + 1)).min(r.b.len());
    Ok((text(&r.b[at + 1..cut]), end))
}

fn parameter(
    r: &Bytes<'_>,
    pos: usize,
    body: usize,
    record_end: usize,
    name: String,
    locked: bool,
) -> Result<(Parameter, usize), C3dError> {
    let (Some(kind), Some(ndims)) = (r.u8(body), r.u8(body + 1)) else {
        return Err(r.bad(
            body,
            format!("parameter {name:?}: the file ends before its type and dimensions"),
        ));
    };
    let kind = kind as i8;
    let ndims = ndims as usize;
    let dims_end = body + 2 + ndims;
    if dims_end > record_end {
        return Err(r.bad(
            body + 1,
            format!("parameter {name:?}: {ndims} dimensions run past the record (next record at byte {record_end})"),
        ));
    }
    let dims: Vec<usize> = r.b[body + 2..dims_end]
        .iter()
        .map(|&d| d as usize)
        .collect();
    let width = match kind {
        -1 | 1 => 1,
        2 => 2,
        4 => 4,
        _ => {
            return Err(r.bad(
                body,
                format!("parameter {name:?}: data type {kind} is not -1, 1, 2 or 4"),
            ))
        }
    };
    // Up to 255 dimensions of up to 255 each (the standard says 7, files say anything):
    // a saturating product, checked against the record before use (the plain product
    // overflowed on a fuzzed file with 255 dimensions).
    let count: u64 = dims
        .iter()
        .fold(1u64, |acc, &d| acc.saturating_mul(d as u64));
    let data_end = (dims_end as u64).saturating_add(count.saturating_mul(width as u64));
    if data_end > record_end as u64 {
        return Err(r.bad(
            dims_end,
            format!("parameter {name:?}: {count} values of {width} byte(s) run past the record (next record at byte {record_end})"),
        ));
    }
    let data_end = data_end as usize;
    let data = &r.b[dims_end..data_end];
    let p = r.p;
    let value = match kind {
        -1 => {
            let strings = if dims.is_empty() {
                vec![text(data)]
            } else {
                let row = dims[0];
                if row == 0 {
                    Vec::new()
                } else {
                    data.chunks(row).map(text).collect()
                }
            };
            Value::Text(strings)
        }
        1 => Value::Bytes(data.iter().map(|&b| b as i8).collect()),
        2 => Value::Ints(data.chunks_exact(2).map(|c| p.i16([c[0], c[1]])).collect()),
        _ => Value::Floats(
            data.chunks_exact(4)
                .map(|c| p.f32([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
    };
    let (description, end) = description(r, data_end, record_end, &name)?;
    Ok((
        Parameter {
            name,
            description,
            locked,
            dims,
            value,
            offset: pos,
        },
        end,
    ))
}

/// An integer parameter read as unsigned 16-bit (writers store counts above 32767 so).
/// A count stored as a float must be a whole number in 0..=65535, as a 16-bit one is:
/// a larger one would size the labels and the frame before the file can bound them.
pub(super) fn count_param(
    path: &Path,
    params: &ParameterSection,
    group: &str,
    name: &str,
) -> Result<Option<usize>, C3dError> {
    let Some(p) = params.get(group, name) else {
        return Ok(None);
    };
    Ok(match &p.value {
        Value::Ints(v) => v.first().map(|&x| usize::from(x as u16)),
        Value::Bytes(v) => v.first().map(|&x| usize::from(x as u8)),
        Value::Floats(v) => match v.first() {
            None => None,
            Some(&x) if x.is_finite() && x >= 0.0 && x <= f32::from(u16::MAX) => Some(x as usize),
            Some(_) => {
                return Err(C3dError::BadParameter {
                    path: path.to_owned(),
                    group: group.into(),
                    name: name.into(),
                    value: p.describe(),
                    reason: "a count must be a whole number from 0 to 65535".into(),
                })
            }
        },
        Value::Text(_) => None,
    })
}
