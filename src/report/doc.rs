//! A report as a list of blocks (headings, paragraphs, figures, tables, inline SVG), rendered both
//! as one self-contained HTML page and as Markdown, so that `report.html` and `report.md` carry
//! the same content.

use std::fmt::Write as _;

/// One element of a report.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A heading of level 1..=4 and its text.
    Heading(u8, String),
    /// A paragraph of plain text.
    Para(String),
    /// An image file (path relative to the report) and its caption.
    Figure {
        /// Relative path of the image.
        src: String,
        /// What the figure shows and what to look for.
        caption: String,
    },
    /// A table: header cells and rows of cells (plain text).
    Table {
        /// Header cells.
        header: Vec<String>,
        /// Rows; each row has as many cells as the header.
        rows: Vec<Vec<String>>,
    },
    /// An SVG drawing embedded in the HTML page (its markup) and also written to `file`, which
    /// the Markdown links to, with a caption.
    InlineSvg {
        /// SVG markup.
        svg: String,
        /// Relative path of the same drawing as a file.
        file: String,
        /// What the drawing shows.
        caption: String,
    },
}

/// A report: a title and its blocks in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Doc {
    /// Title of the page.
    pub title: String,
    /// The blocks.
    pub blocks: Vec<Block>,
}

/// Escapes `&`, `<`, `>` and `"` for HTML text and attribute values.
pub fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Escapes a Markdown table cell: `|` would end the cell and a newline the row.
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;\
color:#222;line-height:1.4}table{border-collapse:collapse;margin:1em 0;font-size:0.9em}\
th,td{border:1px solid #bbb;padding:0.25em 0.5em;vertical-align:top;text-align:left}\
th{background:#eee}figure{margin:1.5em 0}figure img,figure svg{max-width:100%;height:auto;\
border:1px solid #ddd}figcaption{font-size:0.9em;color:#444;margin-top:0.3em}";

impl Doc {
    /// An empty report titled `title`.
    pub fn new(title: impl Into<String>) -> Doc {
        Doc {
            title: title.into(),
            blocks: Vec::new(),
        }
    }

    /// Appends a block.
    pub fn push(&mut self, b: Block) {
        self.blocks.push(b);
    }

    /// Appends a heading.
    pub fn heading(&mut self, level: u8, text: impl Into<String>) {
        self.push(Block::Heading(level.clamp(1, 4), text.into()));
    }

    /// Appends a paragraph.
    pub fn para(&mut self, text: impl Into<String>) {
        self.push(Block::Para(text.into()));
    }

    /// One HTML page with its style sheet inline; images are linked by their relative paths and
    /// SVG drawings are embedded, so the page needs no network access.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
            escape_html(&self.title),
            escape_html(&self.title)
        );
        for b in &self.blocks {
            match b {
                Block::Heading(l, t) => {
                    let l = l + 1;
                    let _ = writeln!(h, "<h{l}>{}</h{l}>", escape_html(t));
                }
                Block::Para(t) => {
                    let _ = writeln!(h, "<p>{}</p>", escape_html(t));
                }
                Block::Figure { src, caption } => {
                    let _ = writeln!(
                        h,
                        "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\" loading=\"lazy\"></a>\
                         <figcaption>{1} <code>{2}</code></figcaption></figure>",
                        escape_html(src),
                        escape_html(caption),
                        escape_html(src)
                    );
                }
                Block::Table { header, rows } => {
                    h.push_str("<table>\n<tr>");
                    for c in header {
                        let _ = write!(h, "<th>{}</th>", escape_html(c));
                    }
                    h.push_str("</tr>\n");
                    for r in rows {
                        h.push_str("<tr>");
                        for c in r {
                            let _ = write!(h, "<td>{}</td>", escape_html(c));
                        }
                        h.push_str("</tr>\n");
                    }
                    h.push_str("</table>\n");
                }
                Block::InlineSvg { svg, file, caption } => {
                    let _ = writeln!(
                        h,
                        "<figure>{svg}<figcaption>{} <a href=\"{}\">{}</a></figcaption></figure>",
                        escape_html(caption),
                        escape_html(file),
                        escape_html(file)
                    );
                }
            }
        }
        h.push_str("</body>\n</html>\n");
        h
    }

    /// The same content as Markdown (figures as image links, tables as pipe tables).
    pub fn to_markdown(&self) -> String {
        let mut m = format!("# {}\n\n", self.title);
        for b in &self.blocks {
            match b {
                Block::Heading(l, t) => {
                    let _ = writeln!(m, "{} {t}\n", "#".repeat(usize::from(*l) + 1));
                }
                Block::Para(t) => {
                    let _ = writeln!(m, "{t}\n");
                }
                Block::Figure { src, caption } => {
                    let _ = writeln!(m, "![{caption}]({src})\n\n*{caption}* (`{src}`)\n");
                }
                Block::Table { header, rows } => {
                    let cells =
                        |r: &[String]| r.iter().map(|c| md_cell(c)).collect::<Vec<_>>().join(" | ");
                    let _ = writeln!(m, "| {} |", cells(header));
                    let _ = writeln!(m, "|{}", "---|".repeat(header.len()));
                    for r in rows {
                        let _ = writeln!(m, "| {} |", cells(r));
                    }
                    m.push('\n');
                }
                Block::InlineSvg { file, caption, .. } => {
                    let _ = writeln!(m, "[{caption}]({file})\n");
                }
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_escapes_text_and_keeps_table_shape() {
        let mut d = Doc::new("a < b");
        d.push(Block::Table {
            header: vec!["k".into(), "v".into()],
            rows: vec![vec!["x & y".into(), "1 | 2".into()]],
        });
        let h = d.to_html();
        assert!(h.contains("<title>a &lt; b</title>"));
        assert!(h.contains("<td>x &amp; y</td><td>1 | 2</td>"));
        assert!(!h.contains("http"), "no network reference in the page");
        let m = d.to_markdown();
        // The pipe inside a cell is escaped, so the row still has exactly two cells.
        assert!(m.contains("| x & y | 1 \\| 2 |"), "{m}");
        assert!(m.contains("|---|---|"));
    }

    #[test]
    fn figures_link_relative_paths_in_both_renderings() {
        let mut d = Doc::new("t");
        d.push(Block::Figure {
            src: "table1/sigma.png".into(),
            caption: "singular values".into(),
        });
        assert!(d.to_html().contains("<img src=\"table1/sigma.png\""));
        assert!(d
            .to_markdown()
            .contains("![singular values](table1/sigma.png)"));
    }
}
