//! The statement list of one generated function: comments, `let` bindings of named
//! temporaries and stores into the outputs, with the bindings nothing reads removed.
//!
//! The algorithms bind every quantity they would keep in a variable (`oR3_01`, the (0, 1)
//! entry of body 3's world rotation); a binding of a constant or of another name emits
//! nothing and returns the value itself, so folded quantities flow on as numbers. At the end
//! [`Emitter::finish`] keeps the bindings the stores need (transitively) and the comments of
//! the joints that still have code.
use super::sym::{deps_of, Prec, Sym};
use std::collections::BTreeSet;

enum Stmt {
    /// A comment; `always`: shown even when no code follows (a joint's heading).
    Comment(String, bool),
    /// `let PATTERN = CODE;` binding the ids (one, or several for a tuple pattern).
    Let { ids: Vec<usize>, names: Vec<String>, code: String, deps: Vec<usize> },
    /// `TARGET = CODE;`, always kept.
    Store { text: String, deps: Vec<usize> },
}

/// The statements of one function body (see the module docs).
#[derive(Default)]
pub(crate) struct Emitter {
    stmts: Vec<Stmt>,
    next: usize,
}

impl Emitter {
    /// A `// ...` line before the statements that follow (dropped when none is kept).
    pub(crate) fn comment(&mut self, text: &str) {
        self.stmts.push(Stmt::Comment(String::from(text), false));
    }

    /// A heading comment that stays when nothing under it does (then saying so).
    pub(crate) fn heading(&mut self, text: &str) {
        self.stmts.push(Stmt::Comment(String::from(text), true));
    }

    /// `let name = x;` unless `x` is a constant or already a plain name; the value to use.
    pub(crate) fn bind(&mut self, name: &str, x: Sym) -> Sym {
        match &x {
            Sym::K(_) => x,
            Sym::E { prec: Prec::Atom, .. } => x,
            _ => {
                let id = self.fresh();
                let deps = x.deps().into_iter().collect();
                self.stmts.push(Stmt::Let {
                    ids: vec![id],
                    names: vec![String::from(name)],
                    code: x.code(),
                    deps,
                });
                Sym::var(name, Some(id))
            }
        }
    }

    /// `let (a, b, ..) = code;` for a call returning a tuple (e.g. `sincos`); the values.
    pub(crate) fn bind_tuple(
        &mut self,
        names: &[&str],
        code: String,
        deps: Vec<usize>,
    ) -> Vec<Sym> {
        let ids: Vec<usize> = names.iter().map(|_| self.fresh()).collect();
        let out = names.iter().zip(&ids).map(|(n, id)| Sym::var(n, Some(*id))).collect();
        let names = names.iter().map(|n| String::from(*n)).collect();
        self.stmts.push(Stmt::Let { ids, names, code, deps });
        out
    }

    /// Binds every entry, `name` followed by the entry's suffix.
    pub(crate) fn bind3(&mut self, name: &str, v: [Sym; 3]) -> [Sym; 3] {
        let [x, y, z] = v;
        [
            self.bind(&format!("{name}x"), x),
            self.bind(&format!("{name}y"), y),
            self.bind(&format!("{name}z"), z),
        ]
    }

    /// Binds a 3x3 matrix's entries as `name_rc`.
    pub(crate) fn bind33(&mut self, name: &str, m: [[Sym; 3]; 3]) -> [[Sym; 3]; 3] {
        let mut r = 0;
        m.map(|row| {
            let mut c = 0;
            let out = row.map(|x| {
                let s = self.bind(&format!("{name}_{r}{c}"), x);
                c += 1;
                s
            });
            r += 1;
            out
        })
    }

    /// `target = x;`.
    pub(crate) fn store(&mut self, target: &str, x: &Sym) {
        let text = format!("{target} = {};", x.code());
        self.stmts.push(Stmt::Store { text, deps: deps_of([x]) });
    }

    /// A statement that reads `deps` and is always kept.
    pub(crate) fn raw(&mut self, text: String, deps: Vec<usize>) {
        self.stmts.push(Stmt::Store { text, deps });
    }

    fn fresh(&mut self) -> usize {
        self.next += 1;
        self.next
    }

    /// The body text, each line indented by `indent`, without dead bindings.
    pub(crate) fn finish(self, indent: &str) -> String {
        let mut live = BTreeSet::new();
        let mut keep = vec![false; self.stmts.len()];
        for (k, s) in self.stmts.iter().enumerate().rev() {
            match s {
                Stmt::Store { deps, .. } => {
                    keep[k] = true;
                    live.extend(deps.iter().copied());
                }
                Stmt::Let { ids, deps, .. } if ids.iter().any(|i| live.contains(i)) => {
                    keep[k] = true;
                    live.extend(deps.iter().copied());
                }
                _ => {}
            }
        }
        // A comment stays when a kept statement follows it before the next comment.
        let mut out = String::new();
        for (k, s) in self.stmts.iter().enumerate() {
            match s {
                Stmt::Comment(c, always) => {
                    let next = self.stmts[k + 1..]
                        .iter()
                        .zip(&keep[k + 1..])
                        .take_while(|(s, _)| !matches!(s, Stmt::Comment(..)))
                        .any(|(_, kept)| *kept);
                    if next {
                        out.push_str(&format!("{indent}// {c}\n"));
                    } else if *always {
                        out.push_str(&format!("{indent}// {c}: nothing to compute here\n"));
                    }
                }
                Stmt::Let { ids, names, code, .. } if keep[k] => {
                    let names: Vec<String> = ids
                        .iter()
                        .zip(names)
                        .map(|(i, n)| if live.contains(i) { n.clone() } else { String::from("_") })
                        .collect();
                    let pattern = if names.len() == 1 {
                        names.concat()
                    } else {
                        format!("({})", names.join(", "))
                    };
                    out.push_str(&format!("{indent}let {pattern} = {code};\n"));
                }
                Stmt::Store { text, .. } => out.push_str(&format!("{indent}{text}\n")),
                Stmt::Let { .. } => {}
            }
        }
        out
    }
}
