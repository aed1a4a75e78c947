//! The report page: `index.md` and `index.html` (figures inline), one section per item, each
//! figure or table with its caption.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub enum Body {
    Figure(PathBuf),
    Table(String),
    /// A table with an HTML rendering of its own (coloured cells).
    HtmlTable {
        md: String,
        html: String,
    },
}

pub struct Item {
    pub title: String,
    pub body: Body,
    pub caption: String,
}

impl Item {
    pub fn figure(title: &str, stem: &Path, caption: &str) -> Self {
        Self {
            title: title.into(),
            body: Body::Figure(stem.to_path_buf()),
            caption: caption.into(),
        }
    }
    pub fn table(title: &str, md: &str) -> Self {
        Self {
            title: title.into(),
            body: Body::Table(md.into()),
            caption: String::new(),
        }
    }
    pub fn html_table(title: &str, md: &str, html: &str, caption: &str) -> Self {
        Self {
            title: title.into(),
            body: Body::HtmlTable {
                md: md.into(),
                html: html.into(),
            },
            caption: caption.into(),
        }
    }
}

fn rel(out: &Path, p: &Path, ext: &str) -> String {
    p.with_extension(ext)
        .strip_prefix(out)
        .map(|r| r.display().to_string())
        .unwrap_or_else(|_| p.with_extension(ext).display().to_string())
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Inline Markdown for HTML: `code` and **bold** only.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in escape(s).split('`').enumerate() {
        if k % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            for (j, b) in part.split("**").enumerate() {
                if j % 2 == 1 {
                    let _ = write!(out, "<b>{b}</b>");
                } else {
                    out.push_str(b);
                }
            }
        }
    }
    out
}

fn md_table_to_html(md: &str) -> String {
    let mut h = String::from("<table>\n");
    for (k, line) in md.lines().enumerate() {
        if k == 1 {
            continue;
        }
        let cells: Vec<&str> = line.trim().trim_matches('|').split('|').collect();
        let tag = if k == 0 { "th" } else { "td" };
        h.push_str("<tr>");
        for c in cells {
            let _ = write!(h, "<{tag}>{}</{tag}>", inline(c.trim()));
        }
        h.push_str("</tr>\n");
    }
    h + "</table>\n"
}

/// Writes `index.md` and `index.html` into `out`; returns the path of `index.md`.
/// The report as `<dir>/validation.md` for a forge to show: the same sections, figures as the
/// PNGs copied to `<dir>/figures/` (no SVG, to keep the repository small), and nothing that
/// depends on when it was made. Returns the page's path.
pub fn publish(
    dir: &Path,
    intro: &str,
    sections: &[(String, Vec<Item>)],
) -> Result<PathBuf, String> {
    let figures = dir.join("figures");
    crate::io::ensure_writable(&figures, 0)?;
    let mut md = format!("# Validation\n\n{intro}\n");
    for (section, items) in sections {
        let _ = writeln!(md, "\n## {section}");
        for it in items {
            let _ = write!(md, "\n### {}\n\n", it.title);
            match &it.body {
                Body::Figure(stem) => {
                    let png = stem.with_extension("png");
                    let name = png
                        .file_name()
                        .map(|n| n.to_string_lossy().to_string())
                        .unwrap_or_default();
                    std::fs::read(&png)
                        .and_then(|b| crate::io::atomic_write(&figures.join(&name), &b))
                        .map_err(|e| format!("{}: {e}", png.display()))?;
                    let _ = write!(md, "![{}](figures/{name})\n\n", it.title);
                }
                Body::Table(t) | Body::HtmlTable { md: t, .. } => {
                    md.push_str(t);
                    md.push('\n');
                }
            }
            if !it.caption.is_empty() {
                let _ = writeln!(md, "{}", it.caption);
            }
        }
    }
    let page = dir.join("validation.md");
    crate::io::atomic_write(&page, md.as_bytes())
        .map_err(|e| format!("{}: {e}", page.display()))?;
    Ok(page)
}

pub fn write(out: &Path, intro: &str, sections: &[(String, Vec<Item>)]) -> Result<PathBuf, String> {
    let mut md = format!("# Report\n\n{intro}\n");
    let mut html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sphpms report</title>\n<style>body{{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em}} img{{max-width:100%;border:1px solid #ddd}} table{{border-collapse:collapse;margin:0.5em 0}} td,th{{border:1px solid #bbb;padding:3px 8px;font-size:90%}} .cap{{color:#333;max-width:1100px}}</style></head><body>\n<h1>Report</h1>\n<p>{}</p>\n",
        inline(intro)
    );
    for (section, items) in sections {
        let _ = writeln!(md, "\n## {section}");
        let _ = writeln!(html, "<h2>{}</h2>", escape(section));
        for it in items {
            let _ = write!(md, "\n### {}\n\n", it.title);
            let _ = writeln!(html, "<h3>{}</h3>", escape(&it.title));
            match &it.body {
                Body::Figure(stem) => {
                    let (png, svg) = (rel(out, stem, "png"), rel(out, stem, "svg"));
                    let _ = write!(md, "![{}]({png})\n\n(SVG: [{svg}]({svg}))\n\n", it.title);
                    let _ = writeln!(
                        html,
                        "<a href=\"{svg}\"><img src=\"{png}\" alt=\"{}\"></a>",
                        escape(&it.title)
                    );
                }
                Body::Table(t) => {
                    md.push_str(t);
                    md.push('\n');
                    html.push_str(&md_table_to_html(t));
                }
                Body::HtmlTable { md: t, html: h } => {
                    md.push_str(t);
                    md.push('\n');
                    html.push_str(h);
                }
            }
            if !it.caption.is_empty() {
                let _ = writeln!(md, "{}", it.caption);
                let _ = writeln!(html, "<p class=\"cap\">{}</p>", inline(&it.caption));
            }
        }
    }
    html.push_str("</body></html>\n");
    let index = out.join("index.md");
    crate::io::atomic_write(&index, md.as_bytes())
        .map_err(|e| format!("{}: {e}", index.display()))?;
    crate::io::atomic_write(&out.join("index.html"), html.as_bytes())
        .map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(index)
}
