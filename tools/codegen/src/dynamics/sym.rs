//! Symbolic scalars for the code generator: an expression over the run-time inputs with the
//! robot's numbers folded in.
//!
//! A [`Sym`] is either a known constant (`f64`) or Rust source text with the let-bound
//! names it reads. Arithmetic folds what a fixed robot makes known: `0 x = 0`, `1 x = x`,
//! `-1 x = -x`, `x + 0 = x`, constant with constant. So a placement rotation whose entries
//! are 0 and ±1 turns a matrix product into selections and sign changes, and a zero offset
//! removes its terms; nothing else is rewritten (no reassociation), so the emitted code
//! computes what the algorithm says, in its order.
//!
//! `0 x = 0`, `x - x = 0` and `x / x = 1` are exact for finite (non-zero) `x` only; a non-finite joint state still reaches every
//! output through the entries that depend on it, and the callers check inputs anyway.
use std::collections::BTreeSet;

/// Operator precedence of an expression's text (for parentheses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Prec {
    /// `a + b`, `a - b`.
    Sum,
    /// `a * b`, `a / b`.
    Product,
    /// A name, a call, a literal.
    Atom,
}

/// A symbolic scalar (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Sym {
    /// A number known when generating.
    K(f64),
    /// `sign * text`: run-time code reading the let-bound values `deps`.
    E {
        /// The source text of the magnitude.
        text: String,
        /// Its precedence.
        prec: Prec,
        /// Whether the value is the negated text.
        neg: bool,
        /// Ids of the let-bound values it reads.
        deps: BTreeSet<usize>,
    },
}

/// A constant literal as the generated code writes it (`{:?}` round-trips every `f64`).
pub(crate) fn literal(k: f64) -> String {
    if k == 0.0 {
        String::from("T::zero()")
    } else if k == 1.0 {
        String::from("T::one()")
    } else {
        format!("T::c({k:?})")
    }
}

impl Sym {
    /// The value named `name` (a let binding or an input) with id `id`.
    pub(crate) fn var(name: &str, id: Option<usize>) -> Sym {
        Sym::E {
            text: String::from(name),
            prec: Prec::Atom,
            neg: false,
            deps: id.into_iter().collect(),
        }
    }

    /// The let-bound values this expression reads.
    pub(crate) fn deps(&self) -> BTreeSet<usize> {
        match self {
            Sym::K(_) => BTreeSet::new(),
            Sym::E { deps, .. } => deps.clone(),
        }
    }

    /// Source text and its precedence.
    pub(crate) fn render(&self) -> (String, Prec) {
        match self {
            Sym::K(k) if *k < 0.0 => (format!("-{}", literal(-k)), Prec::Product),
            Sym::K(k) => (literal(*k), Prec::Atom),
            Sym::E { text, prec, neg: false, .. } => (text.clone(), *prec),
            Sym::E { text, prec, neg: true, .. } => {
                (format!("-{}", paren(text, *prec, Prec::Product)), Prec::Product)
            }
        }
    }

    /// Source text.
    pub(crate) fn code(&self) -> String {
        self.render().0
    }

    fn magnitude(&self) -> (Sym, bool) {
        match self {
            Sym::K(k) => (Sym::K(k.abs()), *k < 0.0),
            Sym::E { text, prec, neg, deps } => {
                (Sym::E { text: text.clone(), prec: *prec, neg: false, deps: deps.clone() }, *neg)
            }
        }
    }

    fn with_sign(self, neg: bool) -> Sym {
        if neg {
            -self
        } else {
            self
        }
    }
}

fn paren(text: &str, prec: Prec, want: Prec) -> String {
    if prec < want {
        format!("({text})")
    } else {
        String::from(text)
    }
}

fn union(a: &Sym, b: &Sym) -> BTreeSet<usize> {
    let mut d = a.deps();
    d.extend(b.deps());
    d
}

impl core::ops::Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        match self {
            Sym::K(k) => Sym::K(-k),
            Sym::E { text, prec, neg, deps } => Sym::E { text, prec, neg: !neg, deps },
        }
    }
}

impl core::ops::Mul for Sym {
    type Output = Sym;
    fn mul(self, b: Sym) -> Sym {
        match (&self, &b) {
            (Sym::K(x), Sym::K(y)) => Sym::K(x * y),
            (Sym::K(k), _) | (_, Sym::K(k)) if *k == 0.0 => Sym::K(0.0),
            (Sym::K(k), e) | (e, Sym::K(k)) if k.abs() == 1.0 => e.clone().with_sign(*k < 0.0),
            _ => {
                let deps = union(&self, &b);
                let ((ma, na), (mb, nb)) = (self.magnitude(), b.magnitude());
                let (ta, pa) = ma.render();
                let (tb, pb) = mb.render();
                // Constants last: `x * T::c(0.5)` reads as a scaled quantity.
                let (ta, pa, tb, pb) =
                    if matches!(ma, Sym::K(_)) { (tb, pb, ta, pa) } else { (ta, pa, tb, pb) };
                let text =
                    format!("{} * {}", paren(&ta, pa, Prec::Product), paren(&tb, pb, Prec::Atom));
                Sym::E { text, prec: Prec::Product, neg: na != nb, deps }
            }
        }
    }
}

/// Whether `a` and `b` are the same text (so `a = b` or `a = -b`).
fn same_text(a: &Sym, b: &Sym) -> Option<bool> {
    match (a, b) {
        (Sym::E { text: t, prec: p, neg: n, .. }, Sym::E { text: u, prec: q, neg: m, .. })
            if t == u && p == q =>
        {
            Some(n == m)
        }
        _ => None,
    }
}

impl core::ops::Div for Sym {
    type Output = Sym;
    fn div(self, b: Sym) -> Sym {
        match (&self, &b) {
            (Sym::K(x), Sym::K(y)) => Sym::K(x / y),
            // `x / x = 1` for the finite non-zero `x` of a valid state (a pivot `D`).
            _ if same_text(&self, &b).is_some() => {
                Sym::K(if same_text(&self, &b) == Some(true) { 1.0 } else { -1.0 })
            }
            (_, Sym::K(k)) if k.abs() == 1.0 => self.with_sign(*k < 0.0),
            (Sym::K(k), _) if *k == 0.0 => Sym::K(0.0),
            _ => {
                let deps = union(&self, &b);
                let ((ma, na), (mb, nb)) = (self.magnitude(), b.magnitude());
                let (ta, pa) = ma.render();
                let (tb, pb) = mb.render();
                let text =
                    format!("{} / {}", paren(&ta, pa, Prec::Product), paren(&tb, pb, Prec::Atom));
                Sym::E { text, prec: Prec::Product, neg: na != nb, deps }
            }
        }
    }
}

impl core::ops::Add for Sym {
    type Output = Sym;
    fn add(self, b: Sym) -> Sym {
        match (&self, &b) {
            (Sym::K(x), Sym::K(y)) => Sym::K(x + y),
            (Sym::K(k), _) if *k == 0.0 => b,
            (_, Sym::K(k)) if *k == 0.0 => self,
            // `x - x = 0` for finite `x` (an end-effector frame at its body's origin).
            _ if same_text(&self, &b) == Some(false) => Sym::K(0.0),
            _ => {
                let deps = union(&self, &b);
                let ((ma, na), (mb, nb)) = (self.magnitude(), b.magnitude());
                // `-a + b` is written `b - a`, `-a - b` as `-(a + b)`.
                let (first, second, minus, neg) = match (na, nb) {
                    (false, false) => (ma, mb, false, false),
                    (false, true) => (ma, mb, true, false),
                    (true, false) => (mb, ma, true, false),
                    (true, true) => (ma, mb, false, true),
                };
                let (t1, p1) = first.render();
                let (t2, p2) = second.render();
                let text = if minus {
                    format!("{} - {}", t1, paren(&t2, p2, Prec::Product))
                } else {
                    format!("{} + {}", paren(&t1, p1, Prec::Sum), paren(&t2, p2, Prec::Product))
                };
                Sym::E { text, prec: Prec::Sum, neg, deps }
            }
        }
    }
}

impl core::ops::Sub for Sym {
    type Output = Sym;
    fn sub(self, b: Sym) -> Sym {
        self + (-b)
    }
}

/// `sum_k a_k b_k`, left to right, zero terms dropped.
pub(crate) fn dot(terms: impl IntoIterator<Item = (Sym, Sym)>) -> Sym {
    terms.into_iter().fold(Sym::K(0.0), |acc, (a, b)| acc + a * b)
}

/// Several symbolic values' dependencies.
pub(crate) fn deps_of<'a>(xs: impl IntoIterator<Item = &'a Sym>) -> Vec<usize> {
    let mut d = BTreeSet::new();
    for x in xs {
        d.extend(x.deps());
    }
    d.into_iter().collect()
}
