//! A small CSV reader for pose tables that reports every problem as `file:line:column`.
//!
//! Comma-separated, one record per line, fields trimmed; a field may be double-quoted (with `""` for a
//! quote) to hold commas. Blank lines and lines starting with `#` are skipped.

use std::fmt;
use std::path::Path;

/// A problem in a CSV file, located to the character.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for CsvError {}

/// One field with where it was.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The text, trimmed and unquoted.
    pub text: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column of the field's first character.
    pub column: usize,
}

/// A parsed table: the header and the records, each a list of fields.
#[derive(Debug, Clone)]
pub struct Table {
    /// The file as the user named it.
    pub file: String,
    /// The first record.
    pub header: Vec<Field>,
    /// The other records.
    pub rows: Vec<Vec<Field>>,
}

impl Table {
    /// Reads and parses `path`.
    pub fn read(path: &Path) -> Result<Self, CsvError> {
        let file = path.display().to_string();
        let text = crate::fileio::read_regular_text(path, crate::fileio::limits::CSV_BYTES)
            .map_err(|e| CsvError {
                file: file.clone(),
                line: 1,
                column: 1,
                message: format!("cannot read the file: {e}"),
            })?;
        Self::parse(&file, &text)
    }

    /// Parses CSV `text` read from `file`.
    pub fn parse(file: &str, text: &str) -> Result<Self, CsvError> {
        let mut records = Vec::new();
        for (index, line) in text.lines().enumerate() {
            let trimmed = line.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            records.push(split_line(file, index + 1, line)?);
        }
        let mut records = records.into_iter();
        let header = records.next().ok_or_else(|| CsvError {
            file: file.to_owned(),
            line: 1,
            column: 1,
            message: "the file is empty: expected a header row".into(),
        })?;
        let table = Self {
            file: file.to_owned(),
            header,
            rows: records.collect(),
        };
        table.check_header()?;
        table.check_widths()?;
        Ok(table)
    }

    fn error(&self, line: usize, column: usize, message: impl Into<String>) -> CsvError {
        CsvError {
            file: self.file.clone(),
            line,
            column,
            message: message.into(),
        }
    }

    /// An error located at `field`.
    pub fn error_at(&self, field: &Field, message: impl Into<String>) -> CsvError {
        self.error(field.line, field.column, message)
    }

    fn check_header(&self) -> Result<(), CsvError> {
        for (i, h) in self.header.iter().enumerate() {
            if h.text.is_empty() {
                return Err(self.error_at(h, "empty column name in the header"));
            }
            if let Some(first) = self.header[..i].iter().find(|o| o.text == h.text) {
                return Err(self.error_at(
                    h,
                    format!("column '{}' repeats column {}", h.text, first.column),
                ));
            }
        }
        Ok(())
    }

    fn check_widths(&self) -> Result<(), CsvError> {
        let width = self.header.len();
        for row in &self.rows {
            if row.len() != width {
                let at = row
                    .get(width)
                    .or(row.last())
                    .map_or((1, 1), |f| (f.line, f.column));
                return Err(self.error(
                    at.0,
                    at.1,
                    format!("{} fields, but the header has {width} columns", row.len()),
                ));
            }
        }
        Ok(())
    }

    /// Index of the column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h.text == name)
    }

    /// The number in `field`: finite, or an error saying why not.
    pub fn number(&self, field: &Field) -> Result<f64, CsvError> {
        if field.text.is_empty() {
            return Err(self.error_at(field, "empty value, expected a number"));
        }
        match field.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.error_at(field, format!("'{}' is not a finite number", field.text))),
            Err(_) => Err(self.error_at(field, format!("'{}' is not a number", field.text))),
        }
    }
}

fn split_line(file: &str, line: usize, text: &str) -> Result<Vec<Field>, CsvError> {
    let chars: Vec<char> = text.chars().collect();
    let mut fields = Vec::new();
    let mut i = 0;
    loop {
        while i < chars.len() && chars[i].is_whitespace() {
            i += 1;
        }
        let column = i + 1;
        let mut value = String::new();
        if i < chars.len() && chars[i] == '"' {
            i += 1;
            loop {
                match chars.get(i) {
                    None => {
                        return Err(CsvError {
                            file: file.to_owned(),
                            line,
                            column,
                            message: "unterminated quoted field".into(),
                        });
                    }
                    Some('"') if chars.get(i + 1) == Some(&'"') => {
                        value.push('"');
                        i += 2;
                    }
                    Some('"') => {
                        i += 1;
                        break;
                    }
                    Some(&c) => {
                        value.push(c);
                        i += 1;
                    }
                }
            }
            while i < chars.len() && chars[i] != ',' {
                if !chars[i].is_whitespace() {
                    return Err(CsvError {
                        file: file.to_owned(),
                        line,
                        column: i + 1,
                        message: "text after a quoted field".into(),
                    });
                }
                i += 1;
            }
        } else {
            while i < chars.len() && chars[i] != ',' {
                value.push(chars[i]);
                i += 1;
            }
            value = value.trim_end().to_owned();
        }
        fields.push(Field {
            text: value,
            line,
            column,
        });
        if i >= chars.len() {
            break;
        }
        i += 1; // the comma
    }
    Ok(fields)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn locates_fields_and_quotes() {
        let t = Table::parse("a.csv", "name, x ,\"y,z\"\nrest,1, 2\n")
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            t.header.iter().map(|f| f.text.as_str()).collect::<Vec<_>>(),
            ["name", "x", "y,z"]
        );
        assert_eq!((t.rows[0][2].line, t.rows[0][2].column), (2, 9));
    }

    #[test]
    fn reports_bad_cells_with_file_line_and_column() {
        let t = Table::parse("q.csv", "x,y\n1,nan\n").unwrap_or_else(|e| panic!("{e}"));
        let e = t.number(&t.rows[0][1]).unwrap_err();
        assert_eq!(e.to_string(), "q.csv:2:3: 'nan' is not a finite number");
        let e = Table::parse("q.csv", "x,y\n1,2,3\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "q.csv:2:5: 3 fields, but the header has 2 columns"
        );
        let e = Table::parse("q.csv", "x,x\n").unwrap_err();
        assert_eq!(e.to_string(), "q.csv:1:3: column 'x' repeats column 1");
        assert!(Table::parse("q.csv", "\n\n").is_err());
        assert!(Table::parse("q.csv", "x\n\"1\n").is_err());
    }
}
