//! The shape of the study schema, read from its serde derive: every key path a study can
//! hold, what each one takes (a mapping and its keys, which of them are required, one of
//! an enum's variants, a list, a number …), with no second copy of the schema to keep in
//! step.
//!
//! A walking [`Deserializer`] drives `T::deserialize` and records what the derived code
//! asks for: `deserialize_struct` gives a mapping's keys, `deserialize_enum` its variants,
//! `deserialize_f64` a number, and so on; it answers each request with a made-up value so
//! that the walk goes on into every field. One walk follows one variant of each enum, so
//! the walk is repeated with each other variant chosen; and once per field with that field
//! left out, to learn whether the derived code requires it. The whole walk of [`Study`]
//! takes a few milliseconds and is done once ([`of`]).
//!
//! Paths are written as in error messages, with `[]` for any list index and `NAME` for
//! any key of a free mapping (`cases[].random.NAME.uniform.min`); an enum's variant is a
//! segment of its own (`rig.basis.tabulated.modes`), as in serde_path_to_error's paths.
//!
//! [`Study`]: super::Study

use serde::de::{self, DeserializeOwned, DeserializeSeed, Deserializer, IntoDeserializer, Visitor};
use std::any::TypeId;
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::fmt;
use std::sync::Mutex;

/// The placeholder written for any key of a free mapping (`cases[].random.NAME`).
pub const ANY_KEY: &str = "NAME";

/// What a value of the schema is.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// A mapping with fixed keys (a struct), in the schema's order, each with whether the
    /// study must write it.
    Struct {
        /// The Rust type's name (what serde's own messages say).
        name: &'static str,
        /// (key, required) in the schema's order.
        fields: Vec<(&'static str, bool)>,
    },
    /// One of several variants (an enum), in the schema's order.
    Enum {
        /// The Rust type's name.
        name: &'static str,
        /// (variant, whether it is written alone as a word: a unit variant).
        variants: Vec<(&'static str, bool)>,
    },
    /// A list of values (its entries at `PATH[]`).
    List,
    /// A mapping of free names to values (its values at `PATH.NAME`).
    Map,
    /// A number (f64).
    Number,
    /// A whole number (`signed`: may be negative).
    Integer {
        /// Whether negative values are allowed by the type.
        signed: bool,
    },
    /// true or false.
    Bool,
    /// Text.
    Text,
    /// A value the type reads by itself (a hand-written deserializer or an untagged enum),
    /// with what it says it expects, when the walk learnt it.
    Any {
        /// The type's own description of what it expects.
        expecting: Option<String>,
    },
}

/// One key path of the schema and what it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// The key path (`rig.basis.tabulated.modes[].f_hz`).
    pub path: String,
    /// What the value at the path is.
    pub kind: Kind,
}

/// Every key path of a schema, in the order a walk first reached it.
#[derive(Debug, Clone, Default)]
pub struct Shape {
    nodes: Vec<Node>,
    index: HashMap<String, usize>,
}

impl Shape {
    /// Every node, in walk order (a struct's keys in the schema's order).
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node at a schema path (`[]` and `NAME` form).
    pub fn get(&self, path: &str) -> Option<&Node> {
        self.index.get(path).map(|&i| &self.nodes[i])
    }

    /// A path as an error or a study writes it (`cases[2].random.f.uniform`) in the
    /// schema's form (`cases[].random.NAME.uniform`).
    pub fn normalise(&self, path: &str) -> String {
        let mut out = String::new();
        for part in path.split('.').filter(|p| !p.is_empty()) {
            let (key, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            if !key.is_empty() {
                let free = matches!(self.get(&out).map(|n| &n.kind), Some(Kind::Map));
                let key = if free { ANY_KEY } else { key };
                out = if out.is_empty() {
                    key.to_string()
                } else {
                    format!("{out}.{key}")
                };
            }
            for _ in rest.matches('[') {
                out.push_str("[]");
            }
        }
        out
    }

    /// What the value at `path` (either form) must be, in words: "a mapping with the keys
    /// `kc` (required), `cc`, …", "one of `mc`, `sobol`, …", "a number".
    pub fn describe(&self, path: &str) -> Option<String> {
        let path = self.normalise(path);
        self.get(&path).map(|n| self.words(n, true))
    }

    fn child(&self, path: &str, key: &str) -> Option<&Node> {
        self.get(&format!("{path}.{key}"))
    }

    /// A variant's settings in a few characters: `{min, max}`, `{model, n_modes, xi;
    /// optional measured}`, `a number`.
    fn compact(&self, n: &Node) -> String {
        match &n.kind {
            Kind::Struct { fields, .. } => {
                let pick = |req: bool| -> Vec<&str> {
                    fields
                        .iter()
                        .filter(|(_, r)| *r == req)
                        .map(|(f, _)| *f)
                        .collect()
                };
                let (required, optional) = (pick(true), pick(false));
                match (required.is_empty(), optional.is_empty()) {
                    (_, true) => format!("{{{}}}", required.join(", ")),
                    (true, false) => format!("{{optional {}}}", optional.join(", ")),
                    (false, false) => format!(
                        "{{{}; optional {}}}",
                        required.join(", "),
                        optional.join(", ")
                    ),
                }
            }
            _ => self.words(n, false),
        }
    }

    fn words(&self, n: &Node, deep: bool) -> String {
        match &n.kind {
            Kind::Struct { fields, .. } => {
                let keys: Vec<String> = fields
                    .iter()
                    .map(|(f, req)| {
                        if *req {
                            format!("`{f}` (required)")
                        } else {
                            format!("`{f}`")
                        }
                    })
                    .collect();
                if keys.is_empty() {
                    "an empty mapping".into()
                } else {
                    format!("a mapping with the keys {}", keys.join(", "))
                }
            }
            Kind::Enum { variants, .. } => {
                let words: Vec<String> = variants
                    .iter()
                    .filter(|(_, unit)| *unit)
                    .map(|(v, _)| format!("`{v}`"))
                    .collect();
                let data: Vec<String> = variants
                    .iter()
                    .filter(|(_, unit)| !*unit)
                    .map(|(v, _)| match self.child(&n.path, v) {
                        Some(inner) if deep => format!("`{v}: {}`", self.compact(inner)),
                        _ => format!("`{v}: …`"),
                    })
                    .collect();
                let words = match words.len() {
                    0 => None,
                    1 => Some(words[0].clone()),
                    _ => Some(format!("one of {}", words.join(", "))),
                };
                let data = match data.len() {
                    0 => None,
                    1 => Some(format!("a mapping with the one key {}", data[0])),
                    _ => Some(format!(
                        "a mapping with one key, one of {}",
                        data.join(", ")
                    )),
                };
                match (words, data) {
                    (Some(w), Some(d)) => format!("{w}, or {d}"),
                    (Some(w), None) => w,
                    (None, Some(d)) => d,
                    (None, None) => "nothing (an enum without variants)".into(),
                }
            }
            Kind::List => match self.get(&format!("{}[]", n.path)) {
                Some(item) if deep => format!(
                    "a list (one `- ` entry per item), each {}",
                    self.words(item, false)
                ),
                _ => "a list".into(),
            },
            Kind::Map => match self.get(&format!("{}.{ANY_KEY}", n.path)) {
                Some(v) if deep => format!(
                    "a mapping of names to values, each {}",
                    self.words(v, false)
                ),
                _ => "a mapping of names to values".into(),
            },
            Kind::Number => "a number".into(),
            Kind::Integer { signed: false } => "a whole number (0 or more)".into(),
            Kind::Integer { signed: true } => "a whole number".into(),
            Kind::Bool => "true or false".into(),
            Kind::Text => "text".into(),
            Kind::Any { expecting: Some(e) } => e.clone(),
            Kind::Any { expecting: None } => "a number, a word or true/false".into(),
        }
    }

    fn record(&mut self, path: &str, kind: Kind) {
        match self.index.get(path) {
            Some(&i) => {
                // a later walk may know more: the expectation of a self-read value
                if let (Kind::Any { expecting: None }, Kind::Any { expecting: Some(_) }) =
                    (&self.nodes[i].kind, &kind)
                {
                    self.nodes[i].kind = kind;
                }
            }
            None => {
                self.index.insert(path.to_string(), self.nodes.len());
                self.nodes.push(Node {
                    path: path.to_string(),
                    kind,
                });
            }
        }
    }

    fn set_required(&mut self, path: &str, field: &str, required: bool) {
        if let Some(&i) = self.index.get(path)
            && let Kind::Struct { fields, .. } = &mut self.nodes[i].kind
            && let Some(f) = fields.iter_mut().find(|(f, _)| *f == field)
        {
            f.1 = required;
        }
    }

    fn set_unit(&mut self, path: &str, variant: &str, unit: bool) {
        if let Some(&i) = self.index.get(path)
            && let Kind::Enum { variants, .. } = &mut self.nodes[i].kind
            && let Some(v) = variants.iter_mut().find(|(v, _)| *v == variant)
        {
            v.1 = unit;
        }
    }
}

/// The shape of `T`'s schema (walked once per type, then kept).
pub fn of<T: DeserializeOwned + 'static>() -> &'static Shape {
    static CACHE: Mutex<Vec<(TypeId, &'static Shape)>> = Mutex::new(Vec::new());
    let id = TypeId::of::<T>();
    let mut cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, s)) = cache.iter().find(|(t, _)| *t == id) {
        return s;
    }
    let s: &'static Shape = Box::leak(Box::new(walk::<T>()));
    cache.push((id, s));
    s
}

/// One walk's choices: the variant taken at each enum path (the first when absent), and
/// the field left out (to learn whether it is required).
#[derive(Debug, Clone, Default)]
struct Config {
    variants: Vec<(String, usize)>,
    omit: Option<(String, &'static str)>,
}

/// What the walks found and what is left to walk.
#[derive(Default)]
struct State {
    shape: Shape,
    config: Config,
    /// Enum paths whose variants are walked (or queued).
    explored: HashSet<String>,
    /// Struct paths whose fields' omission is walked (or queued).
    omissions: HashSet<String>,
    /// Self-read values answered with a mapping instead of a number.
    any_as_map: HashSet<String>,
    /// A self-read value that refused the number it was given (walk it again as a map).
    failed_any: Option<String>,
    queue: Vec<Config>,
    /// Set when the omitted field turned out to be required.
    omitted_required: bool,
}

/// The most walks made (a bound against a schema that keeps opening new variants).
const MAX_WALKS: usize = 5000;
/// The deepest path walked (the schema has no recursive type; a bound all the same).
const MAX_DEPTH: usize = 64;

fn walk<T: DeserializeOwned>() -> Shape {
    let state = RefCell::new(State::default());
    state.borrow_mut().queue.push(Config::default());
    let mut walks = 0;
    loop {
        let Some(config) = state.borrow_mut().queue.pop() else {
            break;
        };
        walks += 1;
        if walks > MAX_WALKS {
            break;
        }
        let omitting = config.omit.clone();
        {
            let mut s = state.borrow_mut();
            s.config = config.clone();
            s.failed_any = None;
            s.omitted_required = false;
        }
        let result = T::deserialize(Walker {
            state: &state,
            path: String::new(),
            key: false,
        });
        let mut s = state.borrow_mut();
        if let Some(p) = s.failed_any.take()
            && result.is_err()
            && s.any_as_map.insert(p)
        {
            s.queue.push(config);
            continue;
        }
        if let Some((path, field)) = omitting {
            let required = s.omitted_required;
            s.shape.set_required(&path, field, required);
        }
    }
    state.into_inner().shape
}

/// The walking deserializer at one path.
struct Walker<'a> {
    state: &'a RefCell<State>,
    path: String,
    /// Reading a key of a free mapping (answers with [`ANY_KEY`]).
    key: bool,
}

impl<'a> Walker<'a> {
    fn at(&self, path: String) -> Walker<'a> {
        Walker {
            state: self.state,
            path,
            key: false,
        }
    }
    fn join(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }
    fn record(&self, kind: Kind) {
        if !self.key {
            self.state.borrow_mut().shape.record(&self.path, kind);
        }
    }
    fn too_deep(&self) -> bool {
        self.path.matches(['.', '[']).count() > MAX_DEPTH
    }

    /// Walk a struct (or a struct variant) at this path.
    fn fields<'de, V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        if self.too_deep() {
            return Err(de::Error::custom("too deep"));
        }
        self.record(Kind::Struct {
            name,
            fields: fields.iter().map(|f| (*f, false)).collect(),
        });
        let omit = {
            let mut s = self.state.borrow_mut();
            if s.config.omit.is_none() && s.omissions.insert(self.path.clone()) {
                for f in fields {
                    let mut c = s.config.clone();
                    c.omit = Some((self.path.clone(), f));
                    s.queue.push(c);
                }
            }
            match &s.config.omit {
                Some((p, f)) if *p == self.path => Some(*f),
                _ => None,
            }
        };
        let keys: Vec<&'static str> = fields
            .iter()
            .copied()
            .filter(|f| Some(*f) != omit)
            .collect();
        let result = visitor.visit_map(Fields {
            walker: &self,
            keys,
            at: 0,
        });
        if let (Err(e), Some(f)) = (&result, omit)
            && e.missing == Some(f)
        {
            self.state.borrow_mut().omitted_required = true;
        }
        result
    }
}

/// The keys of a struct being walked, each answered by a walker at its path.
struct Fields<'w, 'a> {
    walker: &'w Walker<'a>,
    keys: Vec<&'static str>,
    at: usize,
}

impl<'de> de::MapAccess<'de> for Fields<'_, '_> {
    type Error = WalkError;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, WalkError> {
        match self.keys.get(self.at) {
            Some(k) => seed.deserialize((*k).into_deserializer()).map(Some),
            None => Ok(None),
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, WalkError> {
        let k = self.keys[self.at];
        self.at += 1;
        seed.deserialize(self.walker.at(self.walker.join(k)))
    }
}

/// The one entry of a free mapping (or of a self-read value walked as a mapping).
struct OneEntry<'w, 'a> {
    walker: &'w Walker<'a>,
    done: bool,
    key: &'static str,
}

impl<'de> de::MapAccess<'de> for OneEntry<'_, '_> {
    type Error = WalkError;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, WalkError> {
        if self.done {
            return Ok(None);
        }
        seed.deserialize(Walker {
            state: self.walker.state,
            path: self.walker.path.clone(),
            key: true,
        })
        .map(Some)
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, WalkError> {
        self.done = true;
        let mut value = self.walker.at(self.walker.join(self.key));
        value.key = self.walker.key;
        seed.deserialize(value)
    }
}

/// The one entry of a list.
struct OneItem<'w, 'a> {
    walker: &'w Walker<'a>,
    left: usize,
}

impl<'de> de::SeqAccess<'de> for OneItem<'_, '_> {
    type Error = WalkError;
    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, WalkError> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(self.walker.at(format!("{}[]", self.walker.path)))
            .map(Some)
    }
}

/// The variant a walk takes at an enum.
struct Variant<'w, 'a> {
    walker: &'w Walker<'a>,
    name: &'static str,
}

impl<'de, 'w, 'a> de::EnumAccess<'de> for Variant<'w, 'a> {
    type Error = WalkError;
    type Variant = Self;
    fn variant_seed<V: DeserializeSeed<'de>>(self, seed: V) -> Result<(V::Value, Self), WalkError> {
        let v = seed.deserialize(self.name.into_deserializer())?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for Variant<'_, '_> {
    type Error = WalkError;
    fn unit_variant(self) -> Result<(), WalkError> {
        let mut s = self.walker.state.borrow_mut();
        if !self.walker.key {
            s.shape.set_unit(&self.walker.path, self.name, true);
        }
        Ok(())
    }
    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, WalkError> {
        seed.deserialize(self.walker.at(self.walker.join(self.name)))
    }
    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, WalkError> {
        let w = self.walker.at(self.walker.join(self.name));
        w.record(Kind::List);
        visitor.visit_seq(OneItem {
            walker: &w,
            left: len,
        })
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        let w = self.walker.at(self.walker.join(self.name));
        w.fields(self.name, fields, visitor)
    }
}

/// The walk's error: serde's derive calls `missing_field` for a required key left out, and
/// `invalid_type` with what a self-read value expects.
#[derive(Debug)]
pub struct WalkError {
    missing: Option<&'static str>,
    expecting: Option<String>,
    text: String,
}

impl fmt::Display for WalkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::error::Error for WalkError {}

impl de::Error for WalkError {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        WalkError {
            missing: None,
            expecting: None,
            text: msg.to_string(),
        }
    }
    fn missing_field(field: &'static str) -> Self {
        WalkError {
            missing: Some(field),
            expecting: None,
            text: format!("missing field `{field}`"),
        }
    }
    fn invalid_type(unexp: de::Unexpected, exp: &dyn de::Expected) -> Self {
        WalkError {
            missing: None,
            expecting: Some(exp.to_string()),
            text: format!("invalid type: {unexp}, expected {exp}"),
        }
    }
}

macro_rules! leaf {
    ($($method:ident => $kind:expr, $visit:ident($value:expr);)*) => {$(
        fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
            self.record($kind);
            visitor.$visit($value)
        }
    )*};
}

impl<'de> Deserializer<'de> for Walker<'_> {
    type Error = WalkError;

    leaf! {
        deserialize_bool => Kind::Bool, visit_bool(false);
        deserialize_i8 => Kind::Integer { signed: true }, visit_i64(1);
        deserialize_i16 => Kind::Integer { signed: true }, visit_i64(1);
        deserialize_i32 => Kind::Integer { signed: true }, visit_i64(1);
        deserialize_i64 => Kind::Integer { signed: true }, visit_i64(1);
        deserialize_u8 => Kind::Integer { signed: false }, visit_u64(1);
        deserialize_u16 => Kind::Integer { signed: false }, visit_u64(1);
        deserialize_u32 => Kind::Integer { signed: false }, visit_u64(1);
        deserialize_u64 => Kind::Integer { signed: false }, visit_u64(1);
        deserialize_f32 => Kind::Number, visit_f64(0.5);
        deserialize_f64 => Kind::Number, visit_f64(0.5);
        deserialize_char => Kind::Text, visit_char('x');
        deserialize_bytes => Kind::Text, visit_str("x");
        deserialize_byte_buf => Kind::Text, visit_str("x");
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        if self.key {
            return visitor.visit_str(ANY_KEY);
        }
        self.record(Kind::Text);
        visitor.visit_str("x")
    }
    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        self.deserialize_str(visitor)
    }
    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        // the key of a self-read value walked as a mapping: its first key
        visitor.visit_u64(0)
    }
    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        if self.key {
            return visitor.visit_str(ANY_KEY);
        }
        let as_map = self.state.borrow().any_as_map.contains(&self.path);
        if as_map {
            // its keys are its own: walked, not recorded
            let silent = Walker {
                state: self.state,
                path: self.path.clone(),
                key: true,
            };
            return visitor.visit_map(OneEntry {
                walker: &silent,
                done: false,
                key: ANY_KEY,
            });
        }
        match visitor.visit_f64::<WalkError>(0.5) {
            Ok(v) => {
                self.record(Kind::Any { expecting: None });
                Ok(v)
            }
            Err(e) => {
                self.record(Kind::Any {
                    expecting: e.expecting.clone(),
                });
                self.state.borrow_mut().failed_any = Some(self.path.clone());
                Err(e)
            }
        }
    }
    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        visitor.visit_unit()
    }
    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        visitor.visit_unit()
    }
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        visitor.visit_some(self)
    }
    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        visitor.visit_unit()
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        visitor.visit_newtype_struct(self)
    }
    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        if self.too_deep() {
            return Err(de::Error::custom("too deep"));
        }
        self.record(Kind::List);
        visitor.visit_seq(OneItem {
            walker: &self,
            left: 1,
        })
    }
    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        self.record(Kind::List);
        visitor.visit_seq(OneItem {
            walker: &self,
            left: len,
        })
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        self.deserialize_tuple(len, visitor)
    }
    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, WalkError> {
        if self.too_deep() {
            return Err(de::Error::custom("too deep"));
        }
        self.record(Kind::Map);
        visitor.visit_map(OneEntry {
            walker: &self,
            done: false,
            key: ANY_KEY,
        })
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        self.fields(name, fields, visitor)
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, WalkError> {
        if variants.is_empty() {
            return Err(de::Error::custom("an enum without variants"));
        }
        self.record(Kind::Enum {
            name,
            variants: variants.iter().map(|v| (*v, false)).collect(),
        });
        let chosen = {
            let mut s = self.state.borrow_mut();
            let chosen = s
                .config
                .variants
                .iter()
                .find(|(p, _)| *p == self.path)
                .map_or(0, |(_, i)| *i);
            if s.config.omit.is_none() && s.explored.insert(self.path.clone()) {
                for i in 1..variants.len() {
                    let mut c = s.config.clone();
                    c.variants.push((self.path.clone(), i));
                    s.queue.push(c);
                }
            }
            chosen
        };
        visitor.visit_enum(Variant {
            walker: &self,
            name: variants[chosen.min(variants.len() - 1)],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Study;

    #[test]
    fn the_study_schema_is_walked_whole() {
        let s = of::<Study>();
        let kind = |p: &str| s.get(p).map(|n| n.kind.clone());
        assert_eq!(kind("support.kc"), Some(Kind::Number));
        assert_eq!(kind("rig.basis.tabulated.modes[].f_hz"), Some(Kind::Number));
        assert_eq!(kind("rig.basis.hybrid.measured[].xi"), Some(Kind::Number));
        assert_eq!(
            kind("sampling.samples"),
            Some(Kind::Integer { signed: false })
        );
        assert_eq!(kind("cases[].name"), Some(Kind::Text));
        assert_eq!(kind("cases[].random"), Some(Kind::Map));
        assert_eq!(
            kind("cases[].random.NAME.triangular.mode"),
            Some(Kind::Number)
        );
        // every variant of every enum, even inside another variant
        assert!(s.get("expect[].measure.converged.statistics[]").is_some());
        assert!(s.get("rig.basis.beam.model.segments[].e").is_some());
        // the hand-written DrivePoint is walked through its mapping form too
        match kind("rig.basis.beam.model.drive_at") {
            Some(Kind::Any { expecting: Some(e) }) => assert!(e.contains("position"), "{e}"),
            k => panic!("{k:?}"),
        }
        // required keys as the derive has them
        match kind("support") {
            Some(Kind::Struct { fields, .. }) => assert_eq!(
                fields,
                vec![
                    ("kc", true),
                    ("cc", false),
                    ("gap", true),
                    ("x", false),
                    ("y", false),
                    ("shape", false),
                    ("angle_deg", false),
                    ("lands", false)
                ]
            ),
            k => panic!("{k:?}"),
        }
        match kind("friction.model") {
            Some(Kind::Enum { variants, .. }) => {
                assert_eq!(variants, vec![("stick_slip", true), ("regularized", true)])
            }
            k => panic!("{k:?}"),
        }
        match kind("analysis.bandwidth") {
            Some(Kind::Enum { variants, .. }) => {
                assert!(variants.contains(&("isj", true)) && variants.contains(&("fixed", false)))
            }
            k => panic!("{k:?}"),
        }
    }

    #[test]
    fn error_paths_are_normalised_and_described() {
        let s = of::<Study>();
        assert_eq!(
            s.normalise("cases[3].random.f.uniform.min"),
            "cases[].random.NAME.uniform.min"
        );
        assert_eq!(
            s.normalise("rig.basis.tabulated.modes[0]"),
            "rig.basis.tabulated.modes[]"
        );
        assert_eq!(
            s.describe("rig.basis.tabulated").as_deref(),
            Some("a mapping with the keys `modes` (required)")
        );
        assert_eq!(
            s.describe("friction.model").as_deref(),
            Some("one of `stick_slip`, `regularized`")
        );
        let d = s.describe("cases[0].random.g").unwrap();
        assert!(
            d.starts_with(
                "a mapping with one key, one of `uniform: {min, max}`, `normal: {mean, sd}`"
            ),
            "{d}"
        );
        assert!(d.ends_with("`fixed: a number`"), "{d}");
        let d = s.describe("rig.basis").unwrap();
        assert!(
            d.contains("`beam: {model, n_modes, xi; optional measured, fit}`"),
            "{d}"
        );
        assert_eq!(s.describe("support.kc").as_deref(), Some("a number"));
        assert_eq!(s.describe("no.such.key"), None);
    }
}
