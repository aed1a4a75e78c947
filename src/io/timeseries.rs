//! `timeseries.csv`: one row per output step. The whole file is rewritten atomically at every
//! row (it is small: a few hundred rows), so that after a crash it is complete up to its last
//! row and never ends in half a line.

use std::path::{Path, PathBuf};

/// The rows recorded so far (kept in memory for the metrics) and the file they go to.
pub struct TimeSeries {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    out: Option<(PathBuf, String)>,
}

fn line(row: &[f64]) -> String {
    let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
    cells.join(",") + "\n"
}

impl TimeSeries {
    /// A series written to `path` (or only kept in memory if `path` is `None`), starting with
    /// `rows` (those of a checkpoint when a run resumes, else none).
    pub fn create(
        path: Option<&Path>,
        columns: Vec<String>,
        rows: Vec<Vec<f64>>,
    ) -> std::io::Result<Self> {
        let mut s = Self {
            out: path.map(|p| (p.to_path_buf(), columns.join(",") + "\n")),
            columns,
            rows: Vec::new(),
        };
        for r in rows {
            s.check(&r)?;
            if let Some((_, text)) = &mut s.out {
                text.push_str(&line(&r));
            }
            s.rows.push(r);
        }
        s.flush()?;
        Ok(s)
    }

    fn check(&self, row: &[f64]) -> std::io::Result<()> {
        if row.len() != self.columns.len() {
            return Err(std::io::Error::other(format!(
                "timeseries row has {} values for {} columns",
                row.len(),
                self.columns.len()
            )));
        }
        Ok(())
    }

    fn flush(&self) -> std::io::Result<()> {
        match &self.out {
            Some((path, text)) => super::atomic_write(path, text.as_bytes()),
            None => Ok(()),
        }
    }

    pub fn push(&mut self, row: Vec<f64>) -> std::io::Result<()> {
        self.check(&row)?;
        if let Some((_, text)) = &mut self.out {
            text.push_str(&line(&row));
        }
        self.rows.push(row);
        self.flush()
    }

    /// The values of one column, or `None` if there is no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}
