//! `posespace weights`: blendshape weights of query poses against sample poses, as CSV.

use super::csv::{CsvError, Table};
use super::{CliError, Output};
use crate::interp::{BuildError, BuildOptions, Extrapolation, PoseSpace};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `posespace weights`.
#[derive(Debug, clap::Args)]
pub struct WeightsArgs {
    /// Sample poses: a header of DOF names (optionally a first column `name`), one row per pose.
    #[arg(long, value_name = "S.csv")]
    pub samples: PathBuf,
    /// Query poses: a header with the same DOF names in any order, one row per query.
    #[arg(long, value_name = "Q.csv")]
    pub queries: PathBuf,
    /// Behaviour outside the hull of the samples: `clamp`, `fade[:RADIUS]` (normalised units,
    /// default 0.25) or `radial`.
    #[arg(long, default_value = "clamp", value_parser = parse_extrapolation)]
    pub extrapolation: Extrapolation,
    /// Normalisation range of a DOF (default: the samples' bounding box). Repeatable.
    #[arg(long = "range", value_name = "DOF=MIN:MAX")]
    pub ranges: Vec<String>,
    /// The rest pose for `fade` and `radial`: a sample name or `s<index>` (default: the sample whose
    /// values are all zero).
    #[arg(long, value_name = "NAME")]
    pub rest: Option<String>,
}

/// Parses `clamp`, `fade`, `fade:0.3` or `radial`.
pub fn parse_extrapolation(text: &str) -> Result<Extrapolation, String> {
    let (mode, parameter) = match text.split_once(':') {
        Some((m, p)) => (m, Some(p)),
        None => (text, None),
    };
    match (mode, parameter) {
        ("clamp", None) => Ok(Extrapolation::Clamp),
        ("radial", None) => Ok(Extrapolation::Radial),
        ("fade", None) => Ok(Extrapolation::Fade { radius: 0.25 }),
        ("fade", Some(r)) => match r.parse::<f64>() {
            Ok(radius) if radius.is_finite() && radius > 0.0 => Ok(Extrapolation::Fade { radius }),
            _ => Err(format!("fade radius '{r}' must be a positive number")),
        },
        _ => Err(format!(
            "'{text}' is not one of clamp, fade[:RADIUS], radial"
        )),
    }
}

/// Sample poses read from a CSV table.
pub struct SampleTable {
    /// DOF names, in column order.
    pub dofs: Vec<String>,
    /// Sample names (`s0`, `s1`, ... without a name column).
    pub names: Vec<String>,
    /// One row of values per sample.
    pub values: Vec<Vec<f64>>,
    /// The line each sample came from.
    pub lines: Vec<usize>,
    /// Whether the file had a name column.
    pub named: bool,
}

/// Reads sample poses: DOF columns and an optional leading `name` column.
pub fn read_samples(table: &Table) -> Result<SampleTable, CsvError> {
    let named = table.header.first().is_some_and(|h| h.text == "name");
    let skip = usize::from(named);
    let dofs: Vec<String> = table.header[skip..]
        .iter()
        .map(|h| h.text.clone())
        .collect();
    if dofs.is_empty() {
        let at = table.header.first().map_or((1, 1), |h| (h.line, h.column));
        return Err(CsvError {
            file: table.file.clone(),
            line: at.0,
            column: at.1,
            message: "no DOF columns".into(),
        });
    }
    if let Some(h) = table.header[skip..].iter().find(|h| h.text == "name") {
        return Err(table.error_at(h, "'name' must be the first column"));
    }
    let mut out = SampleTable {
        dofs,
        names: Vec::new(),
        values: Vec::new(),
        lines: Vec::new(),
        named,
    };
    for (i, row) in table.rows.iter().enumerate() {
        let name = if named {
            row[0].text.clone()
        } else {
            format!("s{i}")
        };
        if named {
            if name.is_empty() {
                return Err(table.error_at(&row[0], "empty sample name"));
            }
            if let Some(j) = out.names.iter().position(|n| *n == name) {
                return Err(table.error_at(
                    &row[0],
                    format!("sample name '{name}' repeats line {}", out.lines[j]),
                ));
            }
        }
        let values = row[skip..]
            .iter()
            .map(|f| table.number(f))
            .collect::<Result<Vec<f64>, _>>()?;
        out.names.push(name);
        out.values.push(values);
        out.lines.push(row[0].line);
    }
    if out.values.is_empty() {
        return Err(CsvError {
            file: table.file.clone(),
            line: 1,
            column: 1,
            message: "no sample rows".into(),
        });
    }
    Ok(out)
}

/// Parses `--range DOF=MIN:MAX` arguments into per-DOF ranges, defaulting to the samples' bounds.
pub fn ranges_from_args(
    args: &[String],
    samples: &SampleTable,
) -> Result<Vec<(f64, f64)>, CliError> {
    let mut ranges: Vec<(f64, f64)> = (0..samples.dofs.len())
        .map(|c| {
            let (lo, hi) = samples
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v[c]), hi.max(v[c]))
                });
            if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
        })
        .collect();
    for arg in args {
        let bad = || {
            CliError::input(format!(
                "--range '{arg}': expected DOF=MIN:MAX with MIN < MAX"
            ))
        };
        let (dof, span) = arg.split_once('=').ok_or_else(bad)?;
        let (min, max) = span.split_once(':').ok_or_else(bad)?;
        let (min, max): (f64, f64) = (
            min.trim().parse().map_err(|_| bad())?,
            max.trim().parse().map_err(|_| bad())?,
        );
        if !(min.is_finite() && max.is_finite() && min < max) {
            return Err(bad());
        }
        let index = samples
            .dofs
            .iter()
            .position(|d| d == dof.trim())
            .ok_or_else(|| {
                CliError::input(format!(
                    "--range '{arg}': unknown DOF '{dof}' (the samples have {})",
                    samples.dofs.join(", ")
                ))
            })?;
        ranges[index] = (min, max);
    }
    Ok(ranges)
}

/// Finds the rest pose: `--rest NAME`, or the one all-zero sample.
pub fn rest_index(rest: Option<&str>, samples: &SampleTable) -> Result<Option<usize>, CliError> {
    if let Some(name) = rest {
        return samples
            .names
            .iter()
            .position(|n| n == name)
            .map(Some)
            .ok_or_else(|| CliError::input(format!("--rest '{name}': no sample of that name")));
    }
    let zeros: Vec<usize> = (0..samples.values.len())
        .filter(|&i| samples.values[i].iter().all(|&v| v == 0.0))
        .collect();
    Ok(if zeros.len() == 1 {
        Some(zeros[0])
    } else {
        None
    })
}

/// Explains a build error in terms of the sample file.
pub fn build_error(file: &str, samples: &SampleTable, error: BuildError) -> CliError {
    let error_text = error.to_string();
    match error {
        BuildError::DuplicatePoses { first, second } => CliError::input(format!(
            "{file}:{}:1: sample '{}' is the same pose as sample '{}' (line {})",
            samples.lines[second],
            samples.names[second],
            samples.names[first],
            samples.lines[first]
        )),
        BuildError::MissingRest { mode } => CliError::input(format!(
            "{file}: the {mode} extrapolation needs a rest pose: pass --rest NAME, or include one all-zero sample"
        )),
        BuildError::Internal(_) => CliError::internal(format!("{file}: {error_text}")),
        other => CliError::input(format!("{file}: {other}")),
    }
}

/// Runs the command, writing the CSV to `out`.
pub fn run(args: &WeightsArgs, out: &mut Output) -> Result<(), CliError> {
    let sample_table = Table::read(&args.samples)?;
    let samples = read_samples(&sample_table)?;
    let options = BuildOptions {
        ranges: Some(ranges_from_args(&args.ranges, &samples)?),
        extrapolation: args.extrapolation,
        rest: rest_index(args.rest.as_deref(), &samples)?,
    };
    let space = PoseSpace::build(&samples.values, &options)
        .map_err(|e| build_error(&sample_table.file, &samples, e))?;
    let queries = Table::read(&args.queries)?;
    let columns = query_columns(&queries, &samples.dofs)?;
    let mut text = String::new();
    text.push_str(
        &samples
            .names
            .iter()
            .map(|n| csv_field(n))
            .collect::<Vec<_>>()
            .join(","),
    );
    text.push('\n');
    let mut pose = vec![0.0; samples.dofs.len()];
    for row in &queries.rows {
        for (dof, &column) in columns.iter().enumerate() {
            pose[dof] = queries.number(&row[column])?;
        }
        let weights = space.weights(&pose).to_dense(samples.values.len());
        let line: Vec<String> = weights.iter().map(|w| format!("{w}")).collect();
        let _ = writeln!(text, "{}", line.join(","));
    }
    out.write(&text)
}

/// The column of each sample DOF in the query table (matched by name; a `name` column is allowed).
pub fn query_columns(queries: &Table, dofs: &[String]) -> Result<Vec<usize>, CsvError> {
    for h in &queries.header {
        if h.text != "name" && !dofs.contains(&h.text) {
            return Err(queries.error_at(
                h,
                format!(
                    "unknown DOF '{}' (the samples have {})",
                    h.text,
                    dofs.join(", ")
                ),
            ));
        }
    }
    dofs.iter()
        .map(|d| {
            queries.column(d).ok_or_else(|| CsvError {
                file: queries.file.clone(),
                line: queries.header.first().map_or(1, |h| h.line),
                column: 1,
                message: format!("missing DOF column '{d}'"),
            })
        })
        .collect()
}

/// Quotes a CSV field when it needs it.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}
