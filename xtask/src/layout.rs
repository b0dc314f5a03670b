//! A crate's modules and the imports between them, read from its source
//! with `syn`: the circles they make, and the functions that run past a
//! screen.
//!
//! A module may use its own submodules and its ancestors freely: they are
//! one unit, as Rust's privacy treats them. Any other pair of modules that
//! reach each other, through any chain of imports, is a circle; so is a
//! circle among the children of one folder, each child taken with all it
//! holds. Code under `#[cfg(test)]` is left out: a test may reach anywhere.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use syn::visit::Visit;

/// A module's path from the crate root, `[]` for the root itself.
type ModPath = Vec<String>;

/// A crate's modules, each with the file it lives in, and the modules each
/// one names outside itself.
#[derive(Debug, Default)]
pub struct Graph {
    pub files: BTreeMap<ModPath, PathBuf>,
    pub edges: BTreeMap<ModPath, BTreeSet<ModPath>>,
}

/// The modules of the crate whose root file is `root`, and their imports.
pub fn graph(root: &Path) -> Result<Graph, String> {
    let mut files = BTreeMap::new();
    let mut parsed = Vec::new();
    walk(root, Vec::new(), true, &mut files, &mut parsed)?;
    let mut edges: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
    for (module, items) in &parsed {
        let mut names = Names::new(module.clone(), &files);
        for item in items {
            names.visit_item(item);
        }
        for target in names.found {
            let owner = deepest(&files, &target);
            if !related(module, &owner) {
                edges.entry(module.clone()).or_default().insert(owner);
            }
        }
    }
    Ok(Graph { files, edges })
}

/// Reads the module in `file` at `path` and every module it declares.
fn walk(
    file: &Path,
    path: ModPath,
    owns_dir: bool,
    files: &mut BTreeMap<ModPath, PathBuf>,
    parsed: &mut Vec<(ModPath, Vec<syn::Item>)>,
) -> Result<(), String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let ast = syn::parse_file(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    files.insert(path.clone(), file.to_path_buf());
    let dir = if owns_dir {
        file.parent().expect("a file has a folder").to_path_buf()
    } else {
        file.with_extension("")
    };
    let items = in_scope(ast.items);
    inline_modules(&items, &path, &dir, file, files, parsed)?;
    parsed.push((path, items));
    Ok(())
}

/// The declared modules among `items`: a file's are read from `dir`, an
/// inline one's items go on as a module of the same file.
fn inline_modules(
    items: &[syn::Item],
    path: &ModPath,
    dir: &Path,
    file: &Path,
    files: &mut BTreeMap<ModPath, PathBuf>,
    parsed: &mut Vec<(ModPath, Vec<syn::Item>)>,
) -> Result<(), String> {
    for item in items {
        let syn::Item::Mod(m) = item else { continue };
        let name = m.ident.to_string();
        let child: ModPath = path.iter().cloned().chain([name.clone()]).collect();
        match &m.content {
            Some((_, inner)) => {
                let inner = in_scope(inner.clone());
                files.insert(child.clone(), file.to_path_buf());
                inline_modules(&inner, &child, &dir.join(&name), file, files, parsed)?;
                parsed.push((child, inner));
            }
            None => {
                let flat = dir.join(format!("{name}.rs"));
                let (child_file, owns) = if let Some(path) = path_attribute(&m.attrs) {
                    (
                        file.parent().expect("a file has a folder").join(path),
                        false,
                    )
                } else if flat.exists() {
                    (flat, false)
                } else {
                    (dir.join(&name).join("mod.rs"), true)
                };
                walk(&child_file, child, owns, files, parsed)?;
            }
        }
    }
    Ok(())
}

/// The file a `#[path = "..."]` attribute names, relative to the file.
fn path_attribute(attrs: &[syn::Attribute]) -> Option<String> {
    attrs.iter().find_map(|a| match &a.meta {
        syn::Meta::NameValue(nv) if nv.path.is_ident("path") => match &nv.value {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) => Some(s.value()),
            _ => None,
        },
        _ => None,
    })
}

/// Items that are not under `#[cfg(test)]`.
fn in_scope(items: Vec<syn::Item>) -> Vec<syn::Item> {
    items.into_iter().filter(|i| !is_test(attrs(i))).collect()
}

fn attrs(item: &syn::Item) -> &[syn::Attribute] {
    match item {
        syn::Item::Mod(i) => &i.attrs,
        syn::Item::Fn(i) => &i.attrs,
        syn::Item::Use(i) => &i.attrs,
        syn::Item::Impl(i) => &i.attrs,
        syn::Item::Struct(i) => &i.attrs,
        syn::Item::Enum(i) => &i.attrs,
        syn::Item::Const(i) => &i.attrs,
        syn::Item::Static(i) => &i.attrs,
        syn::Item::Trait(i) => &i.attrs,
        _ => &[],
    }
}

fn is_test(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && a.parse_args::<syn::Meta>()
                .is_ok_and(|m| m.path().is_ident("test"))
    })
}

/// The module of `files` that holds `target`: the longest prefix of it that
/// is a module.
fn deepest(files: &BTreeMap<ModPath, PathBuf>, target: &[String]) -> ModPath {
    (0..=target.len())
        .rev()
        .map(|n| target[..n].to_vec())
        .find(|p| files.contains_key(p))
        .unwrap_or_default()
}

/// One module holds the other (or they are the same).
fn related(a: &[String], b: &[String]) -> bool {
    a.starts_with(b) || b.starts_with(a)
}

/// The crate paths a module's items name, made absolute.
struct Names<'a> {
    module: ModPath,
    files: &'a BTreeMap<ModPath, PathBuf>,
    found: BTreeSet<ModPath>,
}

impl<'a> Names<'a> {
    fn new(module: ModPath, files: &'a BTreeMap<ModPath, PathBuf>) -> Self {
        Names {
            module,
            files,
            found: BTreeSet::new(),
        }
    }

    /// `segments` from this module, if they name something of the crate.
    fn absolute(&self, segments: &[String]) -> Option<ModPath> {
        let (first, rest) = segments.split_first()?;
        let mut base = match first.as_str() {
            "crate" => Vec::new(),
            "self" => self.module.clone(),
            "super" => self.module[..self.module.len().saturating_sub(1)].to_vec(),
            name => {
                let child: ModPath = self.module.iter().cloned().chain([name.into()]).collect();
                if !self.files.contains_key(&child) {
                    return None;
                }
                return Some(child.into_iter().chain(rest.iter().cloned()).collect());
            }
        };
        let mut rest = rest;
        while let Some(("super", tail)) = rest.split_first().map(|(h, t)| (h.as_str(), t)) {
            base.pop();
            rest = tail;
        }
        Some(base.into_iter().chain(rest.iter().cloned()).collect())
    }

    fn note(&mut self, segments: &[String]) {
        if let Some(path) = self.absolute(segments) {
            self.found.insert(path);
        }
    }

    fn use_tree(&mut self, prefix: &mut Vec<String>, tree: &syn::UseTree) {
        match tree {
            syn::UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                self.use_tree(prefix, &p.tree);
                prefix.pop();
            }
            syn::UseTree::Name(n) => self.named(prefix, &n.ident),
            syn::UseTree::Rename(r) => self.named(prefix, &r.ident),
            syn::UseTree::Glob(_) => self.note(&prefix.clone()),
            syn::UseTree::Group(g) => g.items.iter().for_each(|t| self.use_tree(prefix, t)),
        }
    }

    fn named(&mut self, prefix: &[String], ident: &syn::Ident) {
        let mut path = prefix.to_vec();
        if ident != "self" {
            path.push(ident.to_string());
        }
        self.note(&path);
    }
}

impl<'ast> Visit<'ast> for Names<'_> {
    fn visit_item_use(&mut self, u: &'ast syn::ItemUse) {
        self.use_tree(&mut Vec::new(), &u.tree);
    }

    fn visit_item_mod(&mut self, _: &'ast syn::ItemMod) {
        // A module's items are its own: they are read as that module.
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let segments: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
        if matches!(
            segments.first().map(String::as_str),
            Some("crate" | "super" | "self")
        ) {
            self.note(&segments);
        }
        syn::visit::visit_path(self, path);
    }

    fn visit_attribute(&mut self, _: &'ast syn::Attribute) {}

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        if !is_test(&f.attrs) {
            syn::visit::visit_impl_item_fn(self, f);
        }
    }
}

/// Every circle of `graph`: first among modules, then among the children
/// of each folder. Each is written `a -> b -> a`, with `crate` for the root.
pub fn circles(graph: &Graph) -> Vec<String> {
    let mut found: Vec<String> = strongly_connected(&graph.edges)
        .into_iter()
        .map(|c| cycle_text(&c))
        .collect();
    for parent in graph.files.keys() {
        let child_of = |m: &ModPath| -> Option<ModPath> {
            (m.len() > parent.len() && m.starts_with(parent)).then(|| m[..=parent.len()].to_vec())
        };
        let mut folder: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
        for (from, tos) in &graph.edges {
            let Some(a) = child_of(from) else { continue };
            for b in tos.iter().filter_map(child_of).filter(|b| *b != a) {
                folder.entry(a.clone()).or_default().insert(b);
            }
        }
        for c in strongly_connected(&folder) {
            let text = format!("{} (folder {})", cycle_text(&c), name(parent));
            if !found.iter().any(|f| f.starts_with(&cycle_text(&c))) {
                found.push(text);
            }
        }
    }
    found
}

fn name(m: &ModPath) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

fn cycle_text(c: &[ModPath]) -> String {
    let mut names: Vec<String> = c.iter().map(name).collect();
    names.push(names[0].clone());
    names.join(" -> ")
}

/// The strongly connected components of more than one node, by Tarjan's
/// algorithm, each in the order in which the search reached them.
fn strongly_connected(edges: &BTreeMap<ModPath, BTreeSet<ModPath>>) -> Vec<Vec<ModPath>> {
    let nodes: BTreeSet<&ModPath> = edges.keys().chain(edges.values().flatten()).collect();
    let mut tarjan = Tarjan {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for n in nodes {
        if !tarjan.index.contains_key(n) {
            tarjan.connect(n.clone());
        }
    }
    tarjan.out
}

struct Tarjan<'a> {
    edges: &'a BTreeMap<ModPath, BTreeSet<ModPath>>,
    index: BTreeMap<ModPath, usize>,
    low: BTreeMap<ModPath, usize>,
    stack: Vec<ModPath>,
    on_stack: BTreeSet<ModPath>,
    next: usize,
    out: Vec<Vec<ModPath>>,
}

impl Tarjan<'_> {
    fn connect(&mut self, v: ModPath) {
        self.index.insert(v.clone(), self.next);
        self.low.insert(v.clone(), self.next);
        self.next += 1;
        self.stack.push(v.clone());
        self.on_stack.insert(v.clone());
        for w in self.edges.get(&v).into_iter().flatten() {
            if !self.index.contains_key(w) {
                self.connect(w.clone());
                let low = self.low[&v].min(self.low[w]);
                self.low.insert(v.clone(), low);
            } else if self.on_stack.contains(w) {
                let low = self.low[&v].min(self.index[w]);
                self.low.insert(v.clone(), low);
            }
        }
        if self.low[&v] == self.index[&v] {
            let mut component = Vec::new();
            while let Some(w) = self.stack.pop() {
                self.on_stack.remove(&w);
                let done = w == v;
                component.push(w);
                if done {
                    break;
                }
            }
            if component.len() > 1 {
                component.reverse();
                self.out.push(component);
            }
        }
    }
}

/// Functions and methods outside tests longer than `limit` lines, as
/// `file:line name (n lines)`.
pub fn long_functions(graph: &Graph, limit: usize) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let files: BTreeSet<&PathBuf> = graph.files.values().collect();
    for file in files {
        let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let ast = syn::parse_file(&text).map_err(|e| format!("{}: {e}", file.display()))?;
        let mut lengths = Lengths {
            limit,
            found: Vec::new(),
        };
        for item in in_scope(ast.items) {
            lengths.visit_item(&item);
        }
        for (line, name, n) in lengths.found {
            out.push(format!("{}:{line} {name} ({n} lines)", file.display()));
        }
    }
    Ok(out)
}

struct Lengths {
    limit: usize,
    found: Vec<(usize, String, usize)>,
}

impl Lengths {
    fn check(&mut self, name: &syn::Ident, span: proc_macro2::Span, body: proc_macro2::Span) {
        let (start, end) = (span.start().line, body.end().line);
        let n = end + 1 - start;
        if n > self.limit {
            self.found.push((start, name.to_string(), n));
        }
    }
}

impl<'ast> Visit<'ast> for Lengths {
    fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
        if !is_test(&f.attrs) {
            let span = syn::spanned::Spanned::span(&f.sig);
            self.check(&f.sig.ident, span, f.block.brace_token.span.close());
            syn::visit::visit_item_fn(self, f);
        }
    }

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        if !is_test(&f.attrs) {
            let span = syn::spanned::Spanned::span(&f.sig);
            self.check(&f.sig.ident, span, f.block.brace_token.span.close());
            syn::visit::visit_impl_item_fn(self, f);
        }
    }

    fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
        if !is_test(&m.attrs) {
            syn::visit::visit_item_mod(self, m);
        }
    }
}
