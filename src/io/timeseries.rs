//! `timeseries.csv`: one row per output step, flushed as it is written.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// The rows recorded so far (kept in memory for the metrics) and the open file.
pub struct TimeSeries {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    out: Option<BufWriter<File>>,
}

impl TimeSeries {
    /// A series written to `path` (or only kept in memory if `path` is `None`).
    pub fn create(path: Option<&Path>, columns: Vec<String>) -> std::io::Result<Self> {
        let out = match path {
            Some(p) => {
                let mut w = BufWriter::new(File::create(p)?);
                writeln!(w, "{}", columns.join(","))?;
                w.flush()?;
                Some(w)
            }
            None => None,
        };
        Ok(Self {
            columns,
            rows: Vec::new(),
            out,
        })
    }

    pub fn push(&mut self, row: Vec<f64>) -> std::io::Result<()> {
        if row.len() != self.columns.len() {
            return Err(std::io::Error::other(format!(
                "timeseries row has {} values for {} columns",
                row.len(),
                self.columns.len()
            )));
        }
        if let Some(w) = &mut self.out {
            let line: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            writeln!(w, "{}", line.join(","))?;
            w.flush()?;
        }
        self.rows.push(row);
        Ok(())
    }

    /// The values of one column, or `None` if there is no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}
