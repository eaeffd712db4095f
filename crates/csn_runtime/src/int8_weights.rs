//! Whether this CPU's int8 kernels compute a quantised network exactly.
//!
//! ONNX Runtime's x86-64 int8 matrix kernels multiply uint8 activations by
//! int8 weights. Without VNNI (AVX512-VNNI or AVX-VNNI: `vpdpbusd`) they use
//! AVX2's `vpmaddubsw`, which adds two u8 × s8 products into a *saturating*
//! int16: 255 · (|w₁| + |w₂|) overflows 32 767 once |w₁| + |w₂| > 128, so
//! full-range int8 weights (−128…127) give wrong sums and weights with
//! |w| ≤ 64 exact ones. On such a CPU full-range weights put a policy's
//! actions far off float32's, while 7-bit weights (−64…64, ONNX Runtime's
//! "reduce range", what `python_train/gaitnet_train/quantize.py` writes)
//! match a VNNI machine's (the measured errors are in `docs/benchmark.md`).
//!
//! [`check`] reads the int8 initializers of an ONNX file (a minimal protobuf
//! walk: `ModelProto.graph` → `GraphProto.initializer` → `TensorProto`) and
//! refuses a file whose int8 weights leave the 7-bit range on a CPU without
//! VNNI; the file is accepted unchanged on CPUs with VNNI and on other
//! architectures (ARM's int8 dot products do not saturate).

use std::fmt;

/// The int8 weight range that the non-VNNI kernels compute exactly.
pub const EXACT_RANGE: (i32, i32) = (-64, 64);

/// The CPU's int8 dot-product instructions, as they matter here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Int8Kernels {
    /// x86-64 with AVX512-VNNI or AVX-VNNI: exact for any int8 weights.
    Vnni,
    /// x86-64 without VNNI: exact only for weights in [`EXACT_RANGE`].
    SaturatingPairs,
    /// Not x86-64: exact for any int8 weights.
    Other,
}

impl Int8Kernels {
    /// The kernels of the CPU this runs on.
    pub fn detect() -> Int8Kernels {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512vnni")
                || std::arch::is_x86_feature_detected!("avxvnni")
            {
                Int8Kernels::Vnni
            } else {
                Int8Kernels::SaturatingPairs
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Int8Kernels::Other
        }
    }
}

impl Int8Kernels {
    /// A short identifier: `vnni`, `saturating_pairs` or `other`.
    pub fn name(&self) -> &'static str {
        match self {
            Int8Kernels::Vnni => "vnni",
            Int8Kernels::SaturatingPairs => "saturating_pairs",
            Int8Kernels::Other => "other",
        }
    }
}

impl fmt::Display for Int8Kernels {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Int8Kernels::Vnni => "x86-64 with VNNI",
            Int8Kernels::SaturatingPairs => "x86-64 without AVX512-VNNI or AVX-VNNI",
            Int8Kernels::Other => "not x86-64",
        })
    }
}

/// One int8 initializer of a network: its name and value range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Int8Tensor {
    /// Initializer name in the graph.
    pub name: String,
    /// Smallest value.
    pub min: i32,
    /// Largest value.
    pub max: i32,
}

impl Int8Tensor {
    /// Whether every value lies in [`EXACT_RANGE`].
    pub fn in_exact_range(&self) -> bool {
        self.min >= EXACT_RANGE.0 && self.max <= EXACT_RANGE.1
    }
}

/// The protobuf wire types this reader meets.
const VARINT: u64 = 0;
const FIXED64: u64 = 1;
const LENGTH_DELIMITED: u64 = 2;
const FIXED32: u64 = 5;
/// `TensorProto.DataType.INT8`.
const ONNX_INT8: u64 = 3;

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, pos: 0 }
    }

    fn varint(&mut self) -> Result<u64, String> {
        let mut value = 0u64;
        for shift in (0..64).step_by(7) {
            let byte = *self.bytes.get(self.pos).ok_or("truncated varint")?;
            self.pos += 1;
            value |= u64::from(byte & 0x7f) << shift;
            if byte & 0x80 == 0 {
                return Ok(value);
            }
        }
        Err("varint longer than 10 bytes".into())
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or("field runs past the end of its message")?;
        let slice = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(slice)
    }

    /// The next field as (number, value), or `None` at the end of the message.
    fn field(&mut self) -> Result<Option<(u64, Field<'a>)>, String> {
        if self.pos == self.bytes.len() {
            return Ok(None);
        }
        let key = self.varint()?;
        let field = match key & 7 {
            VARINT => Field::Varint(self.varint()?),
            FIXED64 => {
                self.take(8)?;
                Field::Skipped
            }
            LENGTH_DELIMITED => {
                let n =
                    usize::try_from(self.varint()?).map_err(|_| "length does not fit in memory")?;
                Field::Bytes(self.take(n)?)
            }
            FIXED32 => {
                self.take(4)?;
                Field::Skipped
            }
            other => return Err(format!("unsupported protobuf wire type {other}")),
        };
        Ok(Some((key >> 3, field)))
    }
}

enum Field<'a> {
    Varint(u64),
    Bytes(&'a [u8]),
    Skipped,
}

/// Fields of `TensorProto` read here (onnx.proto).
const TENSOR_DATA_TYPE: u64 = 2;
const TENSOR_INT32_DATA: u64 = 5;
const TENSOR_NAME: u64 = 8;
const TENSOR_RAW_DATA: u64 = 9;
/// `ModelProto.graph` and `GraphProto.initializer`.
const MODEL_GRAPH: u64 = 7;
const GRAPH_INITIALIZER: u64 = 5;

fn int8_tensor(message: &[u8]) -> Result<Option<Int8Tensor>, String> {
    let (mut name, mut data_type, mut values) = (String::new(), 0, Vec::<i32>::new());
    let mut r = Reader::new(message);
    while let Some((number, field)) = r.field()? {
        match (number, field) {
            (TENSOR_DATA_TYPE, Field::Varint(v)) => data_type = v,
            (TENSOR_NAME, Field::Bytes(b)) => name = String::from_utf8_lossy(b).into_owned(),
            (TENSOR_RAW_DATA, Field::Bytes(b)) => {
                values.extend(b.iter().map(|&v| i32::from(v as i8)))
            }
            // Packed int32_data: int8 values stored one per varint (sign-extended).
            (TENSOR_INT32_DATA, Field::Bytes(b)) => {
                let mut packed = Reader::new(b);
                while packed.pos < b.len() {
                    values.push(packed.varint()? as i64 as i32);
                }
            }
            (TENSOR_INT32_DATA, Field::Varint(v)) => values.push(v as i64 as i32),
            _ => {}
        }
    }
    if data_type != ONNX_INT8 || values.is_empty() {
        return Ok(None);
    }
    let (min, max) = values
        .iter()
        .fold((i32::MAX, i32::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    Ok(Some(Int8Tensor { name, min, max }))
}

/// Why int8 weights cannot be read or would not compute exactly.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Int8WeightsError {
    /// The bytes are not a well-formed protobuf message.
    #[error("{0}")]
    Protobuf(String),
    /// [`check`]: the bytes are not a readable ONNX model.
    #[error("not a readable ONNX model: {0}")]
    Unreadable(String),
    /// [`check`]: a weight lies outside [`EXACT_RANGE`] for saturating kernels.
    #[error(
        "int8 weight `{}` spans [{}, {}], beyond the 7-bit range [{}, {}] that ONNX Runtime's int8 kernels compute exactly on this CPU ({kernels}): \
         their int16 pair sums would saturate (action errors up to 20 % of the range measured); re-export it with 7-bit weights \
         (python_train/gaitnet_train/quantize.py) or run the float32 network",
        tensor.name, tensor.min, tensor.max, EXACT_RANGE.0, EXACT_RANGE.1
    )]
    Saturating {
        /// The offending initializer.
        tensor: Int8Tensor,
        /// The CPU's kernels.
        kernels: Int8Kernels,
    },
}

/// The int8 initializers of the ONNX model `bytes` (a serialised `ModelProto`).
pub fn int8_initializers(bytes: &[u8]) -> Result<Vec<Int8Tensor>, Int8WeightsError> {
    initializers(bytes).map_err(Int8WeightsError::Protobuf)
}

fn initializers(bytes: &[u8]) -> Result<Vec<Int8Tensor>, String> {
    let mut found = Vec::new();
    let mut model = Reader::new(bytes);
    while let Some((number, field)) = model.field()? {
        let (MODEL_GRAPH, Field::Bytes(graph)) = (number, field) else {
            continue;
        };
        let mut g = Reader::new(graph);
        while let Some((number, field)) = g.field()? {
            if let (GRAPH_INITIALIZER, Field::Bytes(tensor)) = (number, field) {
                found.extend(int8_tensor(tensor)?);
            }
        }
    }
    Ok(found)
}

/// Refuses (with the reason) a network whose int8 weights `kernels` would
/// compute with saturated sums; `Ok` where they compute it exactly.
pub fn check(bytes: &[u8], kernels: Int8Kernels) -> Result<(), Int8WeightsError> {
    if kernels != Int8Kernels::SaturatingPairs {
        return Ok(());
    }
    let tensors = initializers(bytes).map_err(Int8WeightsError::Unreadable)?;
    match tensors.iter().find(|t| !t.in_exact_range()) {
        None => Ok(()),
        Some(t) => Err(Int8WeightsError::Saturating {
            tensor: t.clone(),
            kernels,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn varint(mut v: u64, out: &mut Vec<u8>) {
        loop {
            let byte = (v & 0x7f) as u8;
            v >>= 7;
            if v == 0 {
                out.push(byte);
                return;
            }
            out.push(byte | 0x80);
        }
    }

    fn delimited(number: u64, payload: &[u8], out: &mut Vec<u8>) {
        varint(number << 3 | LENGTH_DELIMITED, out);
        varint(payload.len() as u64, out);
        out.extend_from_slice(payload);
    }

    fn tensor(name: &str, data_type: u64, raw: &[i8]) -> Vec<u8> {
        let mut t = Vec::new();
        varint(1 << 3 | VARINT, &mut t); // dims
        varint(raw.len() as u64, &mut t);
        varint(TENSOR_DATA_TYPE << 3 | VARINT, &mut t);
        varint(data_type, &mut t);
        delimited(TENSOR_NAME, name.as_bytes(), &mut t);
        delimited(
            TENSOR_RAW_DATA,
            &raw.iter().map(|&v| v as u8).collect::<Vec<_>>(),
            &mut t,
        );
        t
    }

    fn model(tensors: &[Vec<u8>]) -> Vec<u8> {
        let mut graph = Vec::new();
        delimited(2, b"policy", &mut graph);
        for t in tensors {
            delimited(GRAPH_INITIALIZER, t, &mut graph);
        }
        let mut m = Vec::new();
        varint(1 << 3 | VARINT, &mut m); // ir_version
        varint(8, &mut m);
        delimited(MODEL_GRAPH, &graph, &mut m);
        m
    }

    #[test]
    fn reads_int8_ranges_and_skips_other_types() {
        let bytes = model(&[
            tensor("w7", ONNX_INT8, &[-64, 3, 63]),
            tensor("u8", 2, &[-1, 5]),
            tensor("w8", ONNX_INT8, &[-128, 0, 90]),
        ]);
        let found = int8_initializers(&bytes).unwrap();
        assert_eq!(
            found,
            vec![
                Int8Tensor {
                    name: "w7".into(),
                    min: -64,
                    max: 63
                },
                Int8Tensor {
                    name: "w8".into(),
                    min: -128,
                    max: 90
                }
            ]
        );
        assert!(found[0].in_exact_range() && !found[1].in_exact_range());
        assert!(
            !Int8Tensor {
                name: "w".into(),
                min: -65,
                max: 0
            }
            .in_exact_range()
        );
        assert!(
            Int8Tensor {
                name: "w".into(),
                min: -64,
                max: 64
            }
            .in_exact_range()
        );
    }

    #[test]
    fn full_range_weights_are_refused_only_on_saturating_kernels() {
        let full = model(&[tensor("layer.0.weight_quantized", ONNX_INT8, &[-128, 127])]);
        let reduced = model(&[tensor("layer.0.weight_quantized", ONNX_INT8, &[-64, 64])]);
        let e = check(&full, Int8Kernels::SaturatingPairs)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`layer.0.weight_quantized` spans [-128, 127]")
                && e.contains("without AVX512-VNNI"),
            "{e}"
        );
        assert!(check(&reduced, Int8Kernels::SaturatingPairs).is_ok());
        assert!(
            check(&full, Int8Kernels::Vnni).is_ok() && check(&full, Int8Kernels::Other).is_ok()
        );
    }

    #[test]
    fn truncated_files_are_errors() {
        let bytes = model(&[tensor("w", ONNX_INT8, &[1, 2, 3])]);
        let e = check(&bytes[..bytes.len() - 2], Int8Kernels::SaturatingPairs)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("not a readable ONNX model: field runs past the end"),
            "{e}"
        );
    }
}
