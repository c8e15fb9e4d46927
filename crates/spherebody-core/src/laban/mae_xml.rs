//! MAE's Labanotation XML (version 0.5; furylynx/MAE, the format of its scores and of the
//! corpus's `clap.laban`, `wave.laban`): read into a [`Score`] and written from one.
//!
//! Elements are matched by their local names in any namespace prefix. Read: the header
//! (`version`, `author`s, `title`, `description`), the staff's `measures` and `timing`
//! (`timeUnit` millisecond, second or minute; one `measure` with `beatDuration` and `beats`),
//! column definitions whose pre-sign is a body part (a default limb, a joint, or an area,
//! with a side), and movements (`column`, `measure`, `beat`, `duration`, `hold`, and a
//! `direction` symbol — `vertical` level and `horizontal` direction — or a `turn` with its
//! `direction` and an optional `degree` pin). Anything else the schema allows (paths,
//! relationship bows, pins on direction symbols, pre-signs on single movements, tempo
//! changes) is refused with its line and column rather than dropped. Written: the same
//! layout MAE writes (three-space indentation), so a corpus score is written back byte for
//! byte.

use super::score::*;
use crate::error::{Error, Result};
use roxmltree::{Document, Node};

struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    origin: &'a str,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn at(&self, node: Node, message: impl Into<String>) -> Error {
        let p = self.doc.text_pos_at(node.range().start);
        Error::Parse { location: format!("{}:{}:{}", self.origin, p.row, p.col), message: message.into() }
    }

    fn elements(&self, node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
        node.children().filter(|n| n.is_element())
    }

    fn child(&self, node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
        self.elements(node).find(|n| n.tag_name().name() == name)
    }

    fn need(&self, node: Node<'a, 'i>, name: &str) -> Result<Node<'a, 'i>> {
        self.child(node, name).ok_or_else(|| self.at(node, format!("<{}> needs a <{name}>", node.tag_name().name())))
    }

    fn text(&self, node: Node<'a, 'i>) -> &'a str {
        node.text().unwrap_or("").trim()
    }

    fn number(&self, node: Node<'a, 'i>, name: &str) -> Result<f64> {
        let n = self.need(node, name)?;
        let t = self.text(n);
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.at(n, format!("<{name}>: expected a number, got '{t}'")))
    }

    fn count(&self, node: Node<'a, 'i>, name: &str) -> Result<u32> {
        let n = self.need(node, name)?;
        let t = self.text(n);
        t.parse::<u32>().map_err(|_| self.at(n, format!("<{name}>: expected a whole number ≥ 0, got '{t}'")))
    }

    fn only(&self, node: Node<'a, 'i>, allowed: &[&str]) -> Result<()> {
        for c in self.elements(node) {
            if !allowed.contains(&c.tag_name().name()) {
                return Err(self.at(
                    c,
                    format!("<{}> inside <{}> is not supported (expected {})", c.tag_name().name(), node.tag_name().name(), allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }
}

/// Reads MAE Labanotation XML. `origin` names the text in messages (a file name).
pub fn parse_mae_xml(text: &str, origin: &str) -> Result<Score> {
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        Error::Parse { location: format!("{origin}:{}:{}", p.row, p.col), message: format!("not well-formed XML: {e}") }
    })?;
    let r = Reader { doc: &doc, origin };
    let root = doc.root_element();
    if root.tag_name().name() != "score" {
        return Err(r.at(root, format!("expected a Labanotation <score>, found <{}>", root.tag_name().name())));
    }
    r.only(root, &["version", "author", "title", "description", "staff"])?;
    if let Some(v) = r.child(root, "version") {
        let t = r.text(v);
        if !t.starts_with("0.") {
            return Err(r.at(v, format!("version {t}: this reader knows MAE's version 0.x scores")));
        }
    }
    let authors = r.elements(root).filter(|n| n.tag_name().name() == "author").map(|n| r.text(n).to_string()).collect();
    let title = r.child(root, "title").map(|n| r.text(n).to_string()).unwrap_or_default();
    let description = r.child(root, "description").map(|n| r.text(n).to_string()).unwrap_or_default();
    let staff = r.need(root, "staff")?;
    r.only(staff, &["measures", "timing", "columns", "movements"])?;
    let measures = r.count(staff, "measures")?;
    let timing = r.need(staff, "timing")?;
    r.only(timing, &["timeUnit", "measure"])?;
    let unit_node = r.need(timing, "timeUnit")?;
    let unit_s = match r.text(unit_node) {
        "millisecond" => 1e-3,
        "second" => 1.0,
        "minute" => 60.0,
        other => return Err(r.at(unit_node, format!("<timeUnit>: expected millisecond, second or minute, got '{other}'"))),
    };
    let tempi: Vec<Node> = r.elements(timing).filter(|n| n.tag_name().name() == "measure").collect();
    let Some(&first) = tempi.first() else {
        return Err(r.at(timing, "<timing> needs a <measure> with the beat duration and beats"));
    };
    if let Some(&second) = tempi.get(1) {
        return Err(r.at(second, "a second <measure> in <timing> (a change of tempo) is not supported"));
    }
    r.only(first, &["index", "beatDuration", "beats"])?;
    let beat_duration_s = r.number(first, "beatDuration")? * unit_s;
    let beats_per_measure = r.count(first, "beats")?;
    if !(beat_duration_s > 0.0 && beat_duration_s <= crate::limits::MAX_SCORE_S) || beats_per_measure == 0 {
        return Err(r.at(first, format!("the beat duration ({beat_duration_s} s) must be positive and at most {} s, and the beats per measure positive", crate::limits::MAX_SCORE_S)));
    }
    let mut score = Score {
        title,
        authors,
        description,
        measures,
        beat_duration_s,
        beats_per_measure,
        columns: Vec::new(),
        movements: Vec::new(),
    };
    if let Some(cols) = r.child(staff, "columns") {
        r.only(cols, &["columnDefinition"])?;
        for def in r.elements(cols) {
            let index_node = r.need(def, "index")?;
            let index: i32 = r.text(index_node).parse().map_err(|_| r.at(index_node, "<index>: expected a column number"))?;
            if index == 0 || score.columns.iter().any(|d| d.index == index) {
                return Err(r.at(index_node, format!("column {index}: column 0 is the centre line, and a column is defined once")));
            }
            let pre = r.need(def, "preSign")?;
            let part = body_part(&r, r.need(pre, "bodyPart")?)?;
            score.columns.push(ColumnDef { index, part });
        }
    }
    if let Some(movs) = r.child(staff, "movements") {
        for m in r.elements(movs) {
            if m.tag_name().name() != "movement" {
                return Err(r.at(m, format!("<{}> symbols are not supported (direction and turn symbols are)", m.tag_name().name())));
            }
            let mv = movement(&r, m)?;
            if score.column_part(mv.column).is_none() {
                return Err(r.at(m, format!("column {} is neither a default column (±1, ±2, ±4) nor defined in <columns>", mv.column)));
            }
            score.movements.push(mv);
        }
    }
    Ok(score)
}

fn body_part(r: &Reader, node: Node) -> Result<BodyPart> {
    let side = match r.child(node, "side").map(|n| (n, r.text(n))) {
        None | Some((_, "none")) => None,
        Some((_, "left")) => Some(Side::Left),
        Some((_, "right")) => Some(Side::Right),
        Some((n, other)) => return Err(r.at(n, format!("<side>: expected left, right or none, got '{other}'"))),
    };
    let part = if let Some(limb) = r.child(node, "limb") {
        let default = r.child(limb, "default").ok_or_else(|| r.at(limb, "only default limbs are supported (<limb><default><limb>…)"))?;
        let name_node = r.need(default, "limb")?;
        let name = r.text(name_node);
        Part::Limb(Limb::parse(name).ok_or_else(|| r.at(name_node, format!("unknown limb '{name}'; expected one of {}", names(Limb::ALL, Limb::name))))?)
    } else if let Some(joint) = r.child(node, "joint") {
        let name_node = r.child(joint, "joint").unwrap_or(joint);
        let name = r.text(name_node);
        Part::Extremity(
            Extremity::parse(name)
                .ok_or_else(|| r.at(name_node, format!("unknown joint '{name}'; expected one of {}", names(Extremity::ALL, Extremity::name))))?,
        )
    } else if let Some(area) = r.child(node, "part").or_else(|| r.child(node, "area")) {
        let name = r.text(area);
        Part::Area(Area::parse(name).ok_or_else(|| r.at(area, format!("unknown area '{name}'; expected one of {}", names(Area::ALL, Area::name))))?)
    } else {
        return Err(r.at(node, "<bodyPart> needs a <limb>, <joint> or <part> (digits and surfaces are not supported)"));
    };
    Ok(BodyPart { part, side })
}

fn names<T: Copy>(all: &[T], name: fn(T) -> &'static str) -> String {
    all.iter().map(|&v| name(v)).collect::<Vec<_>>().join(", ")
}

fn movement(r: &Reader, m: Node) -> Result<Movement> {
    r.only(m, &["column", "measure", "beat", "duration", "hold", "direction", "turn"])?;
    let column_node = r.need(m, "column")?;
    let column: i32 = r.text(column_node).parse().map_err(|_| r.at(column_node, "<column>: expected a column number"))?;
    let measure = r.count(m, "measure")?;
    let beat = r.number(m, "beat")?;
    let duration = r.number(m, "duration")?;
    if beat < 0.0 || duration < 0.0 {
        return Err(r.at(m, "<beat> and <duration> must not be negative"));
    }
    let hold = match r.child(m, "hold").map(|n| (n, r.text(n))) {
        None | Some((_, "false")) => false,
        Some((_, "true")) => true,
        Some((n, other)) => return Err(r.at(n, format!("<hold>: expected true or false, got '{other}'"))),
    };
    let symbol = if let Some(d) = r.child(m, "direction") {
        r.only(d, &["vertical", "horizontal"])?;
        let (v, h) = (r.need(d, "vertical")?, r.need(d, "horizontal")?);
        let level = Level::parse(r.text(v)).ok_or_else(|| r.at(v, format!("<vertical>: expected low, middle or high, got '{}'", r.text(v))))?;
        let horizontal = Horizontal::parse(r.text(h)).ok_or_else(|| {
            r.at(h, format!("<horizontal>: expected one of {}, got '{}'", names(&HORIZONTALS, Horizontal::name), r.text(h)))
        })?;
        Symbol::Direction { horizontal, level }
    } else if let Some(t) = r.child(m, "turn") {
        r.only(t, &["direction", "degree"])?;
        let d = r.need(t, "direction")?;
        let clockwise = match r.text(d) {
            "clockwise" => true,
            "counterClockwise" => false,
            other => return Err(r.at(d, format!("<direction> of a turn: expected clockwise or counterClockwise, got '{other}'"))),
        };
        let degrees = match r.child(t, "degree") {
            None => None,
            Some(deg) => {
                let q = r.child(deg, "quantitative").ok_or_else(|| r.at(deg, "only quantitative turn degrees (a pin in degrees) are supported"))?;
                Some(r.number(q, "horizontal")?)
            }
        };
        Symbol::Turn { clockwise, degrees }
    } else {
        return Err(r.at(m, "<movement> needs a <direction> or <turn> symbol"));
    };
    Ok(Movement { column, measure, beat, duration, hold, symbol })
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Writes a score as MAE Labanotation XML (the layout of MAE's own files).
pub fn write_mae_xml(score: &Score) -> String {
    let mut w = Xml { out: String::new(), depth: 0 };
    w.line("<?xml version=\"1.0\"?>");
    w.line("<laban:score xmlns:laban=\"http://www.example.org/labanotation\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:schemaLocation=\"http://www.example.org/labanotation labanotation.xsd \">");
    w.depth = 1;
    w.leaf("version", "0.5");
    for a in &score.authors {
        w.leaf("author", &escape(a));
    }
    w.leaf("title", &escape(&score.title));
    w.leaf("description", &escape(&score.description));
    w.open("staff");
    w.leaf("measures", &score.measures.to_string());
    w.open("timing");
    w.leaf("timeUnit", "millisecond");
    w.open("measure");
    w.leaf("index", "0");
    w.leaf("beatDuration", &format!("{}", round_ms(score.beat_duration_s * 1e3)));
    w.leaf("beats", &score.beats_per_measure.to_string());
    w.close("measure");
    w.close("timing");
    if !score.columns.is_empty() {
        w.open("columns");
        for d in &score.columns {
            w.open("columnDefinition");
            w.leaf("index", &d.index.to_string());
            w.open("preSign");
            w.open("bodyPart");
            match d.part.part {
                Part::Limb(l) => {
                    w.open("limb");
                    w.open("default");
                    w.leaf("limb", l.name());
                    w.close("default");
                    w.close("limb");
                }
                Part::Extremity(e) => {
                    w.open("joint");
                    w.leaf("joint", e.name());
                    w.close("joint");
                }
                Part::Area(a) => w.leaf("part", a.name()),
                Part::Support => {} // refused by Score::validate: support columns are ±1
            }
            w.leaf("side", d.part.side.map(Side::name).unwrap_or("none"));
            w.close("bodyPart");
            w.close("preSign");
            w.close("columnDefinition");
        }
        w.close("columns");
    }
    w.open("movements");
    for m in &score.movements {
        w.open("movement");
        w.leaf("column", &m.column.to_string());
        w.leaf("measure", &m.measure.to_string());
        w.leaf("beat", &format!("{:?}", m.beat));
        w.leaf("duration", &format!("{:?}", m.duration));
        w.leaf("hold", if m.hold { "true" } else { "false" });
        match m.symbol {
            Symbol::Direction { horizontal, level } => {
                w.open("direction");
                w.leaf("vertical", level.name());
                w.leaf("horizontal", horizontal.name());
                w.close("direction");
            }
            Symbol::Turn { clockwise, degrees } => {
                w.open("turn");
                w.leaf("direction", if clockwise { "clockwise" } else { "counterClockwise" });
                if let Some(d) = degrees {
                    w.open("degree");
                    w.open("quantitative");
                    w.leaf("vertical", "middle");
                    w.leaf("horizontal", &format!("{d}"));
                    w.close("quantitative");
                    w.close("degree");
                }
                w.close("turn");
            }
        }
        w.close("movement");
    }
    w.close("movements");
    w.close("staff");
    w.depth = 0;
    w.line("</laban:score>");
    w.out
}

/// Milliseconds as written: whole numbers where they are whole (to a nanosecond).
fn round_ms(ms: f64) -> f64 {
    let r = (ms * 1e6).round() / 1e6;
    if (r - r.round()).abs() < 1e-9 {
        r.round()
    } else {
        r
    }
}

struct Xml {
    out: String,
    depth: usize,
}

impl Xml {
    fn line(&mut self, s: &str) {
        self.out.push_str(&"   ".repeat(self.depth));
        self.out.push_str(s);
        self.out.push('\n');
    }
    fn leaf(&mut self, name: &str, value: &str) {
        self.line(&format!("<laban:{name}>{value}</laban:{name}>"));
    }
    fn open(&mut self, name: &str) {
        self.line(&format!("<laban:{name}>"));
        self.depth += 1;
    }
    fn close(&mut self, name: &str) {
        self.depth -= 1;
        self.line(&format!("</laban:{name}>"));
    }
}
