//! Building an Arrow table column by column and writing it as Parquet.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{
    ArrayRef, BooleanArray, Float64Array, Int64Array, Int8Array, RecordBatch, StringArray,
    UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;

use super::SweepError;

/// Columns of one table, in order; each field carries its unit as metadata (`unit`).
/// Every field is nullable (the schema does not depend on which values are missing).
#[derive(Default)]
pub(crate) struct Table {
    fields: Vec<Field>,
    arrays: Vec<ArrayRef>,
}

impl Table {
    fn push(&mut self, name: &str, dt: DataType, array: ArrayRef, meta: &[(&str, &str)]) {
        let metadata: HashMap<String, String> = meta
            .iter()
            .filter(|(_, v)| !v.is_empty())
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        self.fields
            .push(Field::new(name, dt, true).with_metadata(metadata));
        self.arrays.push(array);
    }

    /// A `float64` column in `unit` (extra metadata pairs after it).
    pub(crate) fn f64(
        &mut self,
        name: &str,
        unit: &str,
        values: Vec<Option<f64>>,
        extra: &[(&str, &str)],
    ) {
        let mut meta = vec![("unit", unit)];
        meta.extend_from_slice(extra);
        self.push(
            name,
            DataType::Float64,
            Arc::new(Float64Array::from(values)),
            &meta,
        );
    }

    /// An `int64` column.
    pub(crate) fn i64(&mut self, name: &str, unit: &str, values: Vec<Option<i64>>) {
        self.push(
            name,
            DataType::Int64,
            Arc::new(Int64Array::from(values)),
            &[("unit", unit)],
        );
    }

    /// An `int8` column.
    pub(crate) fn i8(&mut self, name: &str, unit: &str, values: Vec<Option<i8>>) {
        self.push(
            name,
            DataType::Int8,
            Arc::new(Int8Array::from(values)),
            &[("unit", unit)],
        );
    }

    /// A `uint64` column.
    pub(crate) fn u64(&mut self, name: &str, values: Vec<Option<u64>>) {
        self.push(
            name,
            DataType::UInt64,
            Arc::new(UInt64Array::from(values)),
            &[],
        );
    }

    /// A `utf8` column.
    pub(crate) fn str(&mut self, name: &str, values: Vec<Option<String>>) {
        self.push(
            name,
            DataType::Utf8,
            Arc::new(StringArray::from(values)),
            &[],
        );
    }

    /// A `bool` column.
    pub(crate) fn bool(&mut self, name: &str, values: Vec<Option<bool>>) {
        self.push(
            name,
            DataType::Boolean,
            Arc::new(BooleanArray::from(values)),
            &[],
        );
    }

    /// Write the table to `path` (through a temporary file, renamed when complete), with
    /// `metadata` as the schema's key-value metadata.
    pub(crate) fn write(self, path: &Path, metadata: &[(&str, String)]) -> Result<(), SweepError> {
        let io = |e: &dyn std::fmt::Display| SweepError::io(path, e);
        let md: HashMap<String, String> = metadata
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect();
        let schema = Arc::new(Schema::new(self.fields).with_metadata(md));
        let batch = RecordBatch::try_new(schema.clone(), self.arrays).map_err(|e| io(&e))?;
        let tmp = path.with_extension("parquet.tmp");
        let file = std::fs::File::create(&tmp).map_err(|e| io(&e))?;
        let props = WriterProperties::builder()
            .set_created_by(format!("thermal-creak {}", env!("CARGO_PKG_VERSION")))
            .build();
        let mut w = ArrowWriter::try_new(file, schema, Some(props)).map_err(|e| io(&e))?;
        w.write(&batch).map_err(|e| io(&e))?;
        w.close().map_err(|e| io(&e))?;
        std::fs::rename(&tmp, path).map_err(|e| io(&e))
    }
}
