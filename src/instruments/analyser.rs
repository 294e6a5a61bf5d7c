//! Triggered analyser emulation: a continuous ring buffer; when a channel exceeds the
//! threshold, a record of N points with a pre-trigger fraction is captured on all
//! channels together.

use std::collections::VecDeque;
use std::io::{BufRead, Write};
use std::path::Path;

use super::InstrumentError;

/// Which channel arms the trigger.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TriggerSource {
    /// Any channel exceeding the threshold.
    Any,
    /// Only the channel with this index.
    Channel(usize),
}

/// Settings of the analyser.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AnalyserConfig {
    /// Sample rate (Hz), e.g. 51 200 or 256 000.
    pub sample_rate: f64,
    /// Points per record, e.g. 4096.
    pub record_points: usize,
    /// Fraction of the record before the trigger, e.g. 0.1.
    pub pre_trigger: f64,
    /// Trigger level on `|value|` (units of the channels).
    pub threshold: f64,
    /// Which channel triggers.
    pub source: TriggerSource,
    /// Stop recording after this many records (the analyser's memory).
    pub max_records: usize,
}

impl Default for AnalyserConfig {
    fn default() -> Self {
        Self {
            sample_rate: 51_200.0,
            record_points: 4096,
            pre_trigger: 0.1,
            threshold: 0.01 * 9.80665,
            source: TriggerSource::Any,
            max_records: 1000,
        }
    }
}

/// What a record's CSV file does not hold: a run directory keeps it in
/// `records/index.json` (`RecordIndex::read_record` in `rundir` puts the two together).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordMeta {
    /// Time of the trigger sample (s).
    pub trigger_time: f64,
    /// Sample rate (Hz).
    pub sample_rate: f64,
    /// Index of the channel that triggered.
    pub trigger_channel: usize,
    /// Channel units as column suffixes, one per channel or none.
    pub units: Vec<String>,
}

/// One captured record.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Record {
    /// Time of the trigger sample (s).
    pub trigger_time: f64,
    /// Time of the first sample (s).
    pub start_time: f64,
    /// Sample rate (Hz).
    pub sample_rate: f64,
    /// Channel names.
    pub channels: Vec<String>,
    /// Channel units as column suffixes (`m_s2`, `strain`, `K`, `m`; empty if unknown),
    /// one per channel or none.
    pub units: Vec<String>,
    /// Index of the channel that triggered.
    pub trigger_channel: usize,
    /// Samples per channel: `data[channel][sample]`.
    pub data: Vec<Vec<f64>>,
}

impl Record {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// `true` for a record without samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column name of channel `c`: `name_unit` (or the name without a unit).
    pub fn column_name(&self, c: usize) -> String {
        match self.units.get(c).filter(|u| !u.is_empty()) {
            Some(u) => format!("{}_{u}", self.channels[c]),
            None => self.channels[c].clone(),
        }
    }

    /// Write as CSV: the header `t_s,<channel>_<unit>,...`, then one row per sample (a
    /// plain CSV reader, `pandas.read_csv` included, takes the first line as the header).
    /// What the columns do not hold (trigger time and channel, sample rate, units) is the
    /// caller's to record beside it ([`RecordMeta`]; a run directory's
    /// `records/index.json`).
    pub fn write_csv(&self, path: &Path) -> Result<(), InstrumentError> {
        let io = |e: std::io::Error| InstrumentError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
        let names: Vec<String> = (0..self.channels.len())
            .map(|c| self.column_name(c))
            .collect();
        writeln!(f, "t_s,{}", names.join(",")).map_err(io)?;
        for k in 0..self.len() {
            write!(f, "{}", self.start_time + k as f64 / self.sample_rate).map_err(io)?;
            for ch in &self.data {
                write!(f, ",{}", ch[k]).map_err(io)?;
            }
            writeln!(f).map_err(io)?;
        }
        f.flush().map_err(io)
    }

    /// What [`Record::write_csv`] leaves out of the file.
    pub fn meta(&self) -> RecordMeta {
        RecordMeta {
            trigger_time: self.trigger_time,
            sample_rate: self.sample_rate,
            trigger_channel: self.trigger_channel,
            units: self.units.clone(),
        }
    }

    /// Read a record written by [`Record::write_csv`], with what the file does not hold
    /// (`meta`). A first line starting with `#` (the metadata line of files written by
    /// earlier versions) is skipped.
    pub fn read_csv(path: &Path, meta: &RecordMeta) -> Result<Self, InstrumentError> {
        let bad = |line: usize, message: String| InstrumentError::Io {
            path: path.to_path_buf(),
            message: format!("line {line}: {message}"),
        };
        let file = std::fs::File::open(path).map_err(|e| InstrumentError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let mut lines = std::io::BufReader::new(file)
            .lines()
            .enumerate()
            .filter(|(i, l)| !(*i == 0 && l.as_ref().is_ok_and(|l| l.starts_with('#'))));
        let mut next = |what: &str| -> Result<(usize, String), InstrumentError> {
            match lines.next() {
                Some((i, Ok(l))) => Ok((i + 1, l)),
                Some((i, Err(e))) => Err(bad(i + 1, e.to_string())),
                None => Err(bad(0, format!("missing {what}"))),
            }
        };
        let (trigger_time, sample_rate) = (meta.trigger_time, meta.sample_rate);
        let (trigger_channel, units) = (meta.trigger_channel, meta.units.clone());
        let (hl, header) = next("the column header")?;
        let columns: Vec<&str> = header.split(',').skip(1).collect();
        if !units.is_empty() && units.len() != columns.len() {
            return Err(bad(
                hl,
                format!("{} columns but {} units given", columns.len(), units.len()),
            ));
        }
        let channels: Vec<String> = columns
            .iter()
            .enumerate()
            .map(|(c, name)| match units.get(c).filter(|u| !u.is_empty()) {
                Some(u) => name
                    .strip_suffix(&format!("_{u}"))
                    .unwrap_or(name)
                    .to_string(),
                None => name.to_string(),
            })
            .collect();
        let mut data = vec![Vec::new(); channels.len()];
        let mut start_time = None;
        for (i, line) in lines {
            let line = line.map_err(|e| bad(i + 1, e.to_string()))?;
            let vals: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
            let vals = vals.map_err(|e| bad(i + 1, e.to_string()))?;
            if vals.len() != channels.len() + 1 {
                return Err(bad(
                    i + 1,
                    format!("expected {} columns", channels.len() + 1),
                ));
            }
            start_time.get_or_insert(vals[0]);
            for (d, v) in data.iter_mut().zip(&vals[1..]) {
                d.push(*v);
            }
        }
        Ok(Self {
            trigger_time,
            start_time: start_time.unwrap_or(trigger_time),
            sample_rate,
            channels,
            units,
            trigger_channel,
            data,
        })
    }
}

#[derive(Clone, Debug)]
struct Capture {
    record: Record,
    remaining: usize,
}

/// The analyser: feed it samples on its clock with [`TriggeredAnalyser::push`].
#[derive(Clone, Debug)]
pub struct TriggeredAnalyser {
    config: AnalyserConfig,
    channels: Vec<String>,
    units: Vec<String>,
    armed: Vec<bool>,
    enabled: bool,
    pre: usize,
    ring: VecDeque<(f64, Vec<f64>)>,
    capture: Option<Capture>,
    records: Vec<Record>,
}

impl TriggeredAnalyser {
    /// An analyser over the named channels.
    pub fn new(config: AnalyserConfig, channels: Vec<String>) -> Result<Self, InstrumentError> {
        let range = |parameter: &str, value: f64, range: &str| InstrumentError::OutOfRange {
            parameter: parameter.to_string(),
            value,
            range: range.to_string(),
        };
        if !(config.sample_rate.is_finite() && config.sample_rate > 0.0) {
            return Err(range("sample_rate", config.sample_rate, "(0, inf) Hz"));
        }
        if config.record_points < 2 {
            return Err(range(
                "record_points",
                config.record_points as f64,
                "at least 2",
            ));
        }
        if !(0.0..1.0).contains(&config.pre_trigger) {
            return Err(range("pre_trigger", config.pre_trigger, "[0, 1)"));
        }
        if !(config.threshold.is_finite() && config.threshold > 0.0) {
            return Err(range("threshold", config.threshold, "(0, inf)"));
        }
        if let TriggerSource::Channel(c) = config.source {
            if c >= channels.len() {
                return Err(range(
                    "trigger channel",
                    c as f64,
                    &format!("0 to {}", channels.len().saturating_sub(1)),
                ));
            }
        }
        let pre = (config.pre_trigger * config.record_points as f64).round() as usize;
        Ok(Self {
            config,
            armed: vec![true; channels.len()],
            enabled: true,
            units: Vec::new(),
            channels,
            pre,
            ring: VecDeque::with_capacity(pre + 1),
            capture: None,
            records: Vec::new(),
        })
    }

    /// The settings.
    pub fn config(&self) -> &AnalyserConfig {
        &self.config
    }

    /// Set the channel units written with the records (one per channel).
    #[must_use]
    pub fn with_units(mut self, units: Vec<String>) -> Self {
        self.units = units;
        self
    }

    /// Restrict [`TriggerSource::Any`] to the channels with `mask[c] == true` (all channels
    /// by default); e.g. only the accelerometers, whose units the threshold is in.
    #[must_use]
    pub fn arm_only(mut self, mask: Vec<bool>) -> Self {
        self.armed = (0..self.channels.len())
            .map(|c| mask.get(c).copied().unwrap_or(false))
            .collect();
        self
    }

    /// Enable or disable triggering (samples still fill the ring buffer and a capture in
    /// progress continues): e.g. off while the samples are a synthetic quasi-static
    /// continuation rather than measured dynamics.
    pub fn set_trigger_enabled(&mut self, enabled: bool) {
        self.enabled = enabled;
    }

    /// Samples before the trigger in a record.
    pub fn pre_trigger_points(&self) -> usize {
        self.pre
    }

    /// `true` while a record is being captured.
    pub fn is_capturing(&self) -> bool {
        self.capture.is_some()
    }

    /// Forget the pre-trigger history (the ring buffer), e.g. after a jump of the
    /// clock, so that no record joins samples from both sides of the jump. A capture in
    /// progress is finished as it stands (shorter than N points).
    pub fn clear_history(&mut self) {
        self.ring.clear();
        if let Some(cap) = self.capture.take() {
            self.records.push(cap.record);
        }
    }

    /// Feed one sample of every channel at time `t` (on the analyser's clock).
    pub fn push(&mut self, t: f64, values: &[f64]) {
        if let Some(cap) = &mut self.capture {
            for (d, v) in cap.record.data.iter_mut().zip(values) {
                d.push(*v);
            }
            cap.remaining -= 1;
            if cap.remaining == 0 {
                let done = self.capture.take().expect("capture in progress");
                // Re-arm with the end of the record as the new pre-trigger history.
                self.ring.clear();
                let n = done.record.len();
                for k in n.saturating_sub(self.pre)..n {
                    let tk = done.record.start_time + k as f64 / self.config.sample_rate;
                    self.ring
                        .push_back((tk, done.record.data.iter().map(|c| c[k]).collect()));
                }
                self.records.push(done.record);
            }
            return;
        }
        let armed = self.enabled && self.records.len() < self.config.max_records;
        let fired = armed.then(|| match self.config.source {
            TriggerSource::Any => values
                .iter()
                .zip(&self.armed)
                .position(|(v, armed)| *armed && v.abs() > self.config.threshold),
            TriggerSource::Channel(c) => values
                .get(c)
                .is_some_and(|v| v.abs() > self.config.threshold)
                .then_some(c),
        });
        if let Some(Some(channel)) = fired {
            let mut data = vec![Vec::with_capacity(self.config.record_points); self.channels.len()];
            let start_time = self.ring.front().map_or(t, |(t0, _)| *t0);
            for (_, v) in &self.ring {
                for (d, x) in data.iter_mut().zip(v) {
                    d.push(*x);
                }
            }
            for (d, x) in data.iter_mut().zip(values) {
                d.push(*x);
            }
            let have = self.ring.len() + 1;
            self.ring.clear();
            let record = Record {
                trigger_time: t,
                start_time,
                sample_rate: self.config.sample_rate,
                channels: self.channels.clone(),
                units: self.units.clone(),
                trigger_channel: channel,
                data,
            };
            let remaining = self.config.record_points - have.min(self.config.record_points);
            if remaining == 0 {
                self.records.push(record);
            } else {
                self.capture = Some(Capture { record, remaining });
            }
            return;
        }
        if self.pre > 0 {
            if self.ring.len() == self.pre {
                self.ring.pop_front();
            }
            self.ring.push_back((t, values.to_vec()));
        }
    }

    /// Complete records so far.
    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// Finish: a capture still in progress is kept, shorter than N points.
    pub fn finish(mut self) -> Vec<Record> {
        if let Some(cap) = self.capture.take() {
            self.records.push(cap.record);
        }
        self.records
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_have_n_points_with_the_pre_trigger_fraction() {
        let config = AnalyserConfig {
            sample_rate: 1000.0,
            record_points: 100,
            pre_trigger: 0.1,
            threshold: 0.5,
            source: TriggerSource::Any,
            max_records: 10,
        };
        let mut a = TriggeredAnalyser::new(config, vec!["a".into(), "b".into()]).unwrap();
        for k in 0..1000 {
            let t = k as f64 / 1000.0;
            let burst = if k == 300 || k == 700 { 1.0 } else { 0.0 };
            a.push(t, &[0.0, burst]);
        }
        let recs = a.finish();
        assert_eq!(recs.len(), 2);
        for (r, k) in recs.iter().zip([300, 700]) {
            assert_eq!(r.len(), 100);
            assert_eq!(r.trigger_channel, 1);
            assert!((r.trigger_time - k as f64 / 1000.0).abs() < 1e-12);
            assert!((r.trigger_time - r.start_time - 0.010).abs() < 1e-12);
            assert_eq!(r.data[1][10], 1.0);
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        recs[0].write_csv(&p).unwrap();
        let back = Record::read_csv(&p, &recs[0].meta()).unwrap();
        assert_eq!(back, recs[0]);
        assert_eq!(back.len(), 100);
        assert_eq!(back.channels, recs[0].channels);
        assert_eq!(back.data[1][10], 1.0);
        assert!((back.start_time - recs[0].start_time).abs() < 1e-12);
    }

    fn config() -> AnalyserConfig {
        AnalyserConfig {
            sample_rate: 100.0,
            record_points: 20,
            pre_trigger: 0.25,
            threshold: 0.5,
            source: TriggerSource::Any,
            max_records: 10,
        }
    }

    #[test]
    fn units_round_trip_and_arming_mask() {
        let mut a = TriggeredAnalyser::new(config(), vec!["acc_1".into(), "temp".into()])
            .unwrap()
            .with_units(vec!["m_s2".into(), "K".into()])
            .arm_only(vec![true, false]);
        for k in 0..100 {
            // The temperature channel is always above the threshold: it must not trigger.
            let a1 = if k == 50 { 2.0 } else { 0.0 };
            a.push(k as f64 / 100.0, &[a1, 293.0]);
        }
        let recs = a.finish();
        assert_eq!(recs.len(), 1);
        assert_eq!(recs[0].trigger_channel, 0);
        assert_eq!(recs[0].len(), 20);
        assert!((recs[0].trigger_time - 0.5).abs() < 1e-12);
        assert!((recs[0].start_time - 0.45).abs() < 1e-12);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        recs[0].write_csv(&p).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.lines().next().unwrap() == "t_s,acc_1_m_s2,temp_K",
            "{text}"
        );
        let back = Record::read_csv(&p, &recs[0].meta()).unwrap();
        assert_eq!(back.channels, ["acc_1", "temp"]);
        assert_eq!(back.units, ["m_s2", "K"]);
        assert_eq!(back.data, recs[0].data);
    }

    #[test]
    fn clearing_the_history_keeps_records_apart() {
        let mut a = TriggeredAnalyser::new(config(), vec!["a".into()]).unwrap();
        for k in 0..10 {
            a.push(k as f64 / 100.0, &[0.1]);
        }
        a.clear_history();
        a.set_trigger_enabled(false);
        a.push(4.9, &[3.0]);
        a.set_trigger_enabled(true);
        a.clear_history();
        // After a clock jump the pre-trigger part holds only samples after the jump.
        a.push(5.0, &[0.0]);
        a.push(5.01, &[1.0]);
        assert!(a.is_capturing());
        for k in 2..30 {
            a.push(5.0 + k as f64 / 100.0, &[0.0]);
        }
        let recs = a.finish();
        assert_eq!(recs.len(), 1);
        assert!((recs[0].start_time - 5.0).abs() < 1e-12);
        assert_eq!(recs[0].len(), 20);
    }
}
