//! A recursive-descent parser for the JavaScript dweets are written in: statements (`for`,
//! `while`, `do`, `if`, `with`, blocks, `var`/`let`/`const`, `break`, `continue`, `return`)
//! and expressions with JavaScript's precedence, comma, ternary, assignment and update forms,
//! template literals, and automatic semicolon insertion at line breaks. It parses the subset a
//! mechanical translation can use; anything else (functions, arrays, objects, regular
//! expressions, `new`) is a [`ParseError`] naming what and where, so `dweet port` falls back to
//! the skeleton.

use std::fmt;

/// Where parsing stopped, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// The byte offset in the source.
    pub at: usize,
    /// What was wrong.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at byte {}: {}", self.at, self.message)
    }
}

impl std::error::Error for ParseError {}

type PResult<T> = Result<T, ParseError>;

/// A token.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    /// A number literal.
    Num(f64),
    /// A string literal, escapes resolved.
    Str(String),
    /// A template literal: its text pieces and the source of each `${...}`, with offsets.
    Template(Vec<String>, Vec<(usize, String)>),
    /// An identifier or keyword.
    Ident(String),
    /// Punctuation.
    Punct(&'static str),
    /// The end.
    Eof,
}

#[derive(Debug, Clone)]
struct Token {
    tok: Tok,
    start: usize,
    end: usize,
    nl_before: bool,
}

const PUNCTS: &[&str] = &[
    ">>>=", "...", "===", "!==", "**=", "<<=", ">>=", ">>>", "=>", "==", "!=", "<=", ">=", "&&",
    "||", "??", "?.", "++", "--", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "**", "<<", ">>",
    "{", "}", "(", ")", "[", "]", ";", ",", "<", ">", "+", "-", "*", "/", "%", "&", "|", "^", "!",
    "~", "?", ":", "=", ".",
];

fn err<T>(at: usize, message: impl Into<String>) -> PResult<T> {
    Err(ParseError {
        at,
        message: message.into(),
    })
}

fn lex(src: &str, base: usize) -> PResult<Vec<Token>> {
    let b = src.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    let mut nl = false;
    while i < b.len() {
        let c = b[i];
        if c == b'\n' || c == b'\r' {
            nl = true;
            i += 1;
            continue;
        }
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if c == b'/' && b.get(i + 1) == Some(&b'*') {
            let Some(e) = src[i + 2..].find("*/") else {
                return err(base + i, "unterminated comment");
            };
            if src[i..i + 2 + e].contains('\n') {
                nl = true;
            }
            i += e + 4;
            continue;
        }
        let start = i;
        let tok = if c.is_ascii_digit()
            || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            if c == b'0' && matches!(b.get(i + 1), Some(b'x' | b'X' | b'b' | b'B' | b'o' | b'O')) {
                let radix = match b[i + 1] {
                    b'x' | b'X' => 16,
                    b'b' | b'B' => 2,
                    _ => 8,
                };
                i += 2;
                let s = i;
                while i < b.len() && (b[i] as char).is_digit(radix) {
                    i += 1;
                }
                let v = u64::from_str_radix(&src[s..i], radix).map_err(|_| ParseError {
                    at: base + s,
                    message: "bad number".into(),
                })?;
                Tok::Num(v as f64)
            } else {
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                if i < b.len() && b[i] == b'.' {
                    i += 1;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    let save = i;
                    i += 1;
                    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                        i += 1;
                    }
                    if i < b.len() && b[i].is_ascii_digit() {
                        while i < b.len() && b[i].is_ascii_digit() {
                            i += 1;
                        }
                    } else {
                        i = save;
                    }
                }
                if i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_') {
                    return err(base + i, "a number followed by a letter");
                }
                let text = &src[start..i];
                let v: f64 = text.parse().map_err(|_| ParseError {
                    at: base + start,
                    message: format!("bad number {text}"),
                })?;
                if text.len() > 1 && text.starts_with('0') && text.as_bytes()[1].is_ascii_digit() {
                    return err(base + start, "a legacy octal number");
                }
                Tok::Num(v)
            }
        } else if c.is_ascii_alphabetic()
            || c == b'_'
            || c == b'$'
            || src[i..]
                .chars()
                .next()
                .is_some_and(|ch| !ch.is_ascii() && ch.is_alphabetic())
        {
            // Identifiers as JavaScript has them, non-ASCII letters too (`π`, `θ`).
            while let Some(ch) = src[i..].chars().next() {
                if !(ch.is_alphanumeric() || ch == '_' || ch == '$') {
                    break;
                }
                i += ch.len_utf8();
            }
            Tok::Ident(src[start..i].to_string())
        } else if c == b'\'' || c == b'"' {
            i += 1;
            let mut s = String::new();
            loop {
                let Some(ch) = src[i..].chars().next() else {
                    return err(base + start, "unterminated string");
                };
                i += ch.len_utf8();
                if ch as u32 == c as u32 {
                    break;
                }
                if ch == '\n' {
                    return err(base + start, "a line break in a string");
                }
                if ch == '\\' {
                    let (e, n) = escape(&src[i..]).ok_or(ParseError {
                        at: base + i,
                        message: "an escape the translation does not handle".into(),
                    })?;
                    s.extend(e);
                    i += n;
                } else {
                    s.push(ch);
                }
            }
            Tok::Str(s)
        } else if c == b'`' {
            i += 1;
            let mut pieces = vec![String::new()];
            let mut exprs = Vec::new();
            loop {
                let Some(ch) = src[i..].chars().next() else {
                    return err(base + start, "unterminated template");
                };
                i += ch.len_utf8();
                match ch {
                    '`' => break,
                    '\\' => {
                        let (e, n) = escape(&src[i..]).ok_or(ParseError {
                            at: base + i,
                            message: "an escape the translation does not handle".into(),
                        })?;
                        pieces.last_mut().unwrap().extend(e);
                        i += n;
                    }
                    '$' if src[i..].starts_with('{') => {
                        i += 1;
                        let s = i;
                        let mut depth = 1;
                        while depth > 0 {
                            match b.get(i) {
                                None => return err(base + start, "unterminated ${ in a template"),
                                Some(b'{') => depth += 1,
                                Some(b'}') => depth -= 1,
                                Some(b'`' | b'\'' | b'"') => {
                                    return err(base + i, "a string inside ${...}")
                                }
                                _ => {}
                            }
                            i += 1;
                        }
                        exprs.push((base + s, src[s..i - 1].to_string()));
                        pieces.push(String::new());
                    }
                    '\r' => {} // template literals normalise CRLF to LF
                    _ => pieces.last_mut().unwrap().push(ch),
                }
            }
            Tok::Template(pieces, exprs)
        } else {
            let Some(p) = PUNCTS.iter().find(|p| src[i..].starts_with(**p)) else {
                let ch = src[i..].chars().next().unwrap_or('?');
                return err(base + i, format!("unexpected character {ch:?}"));
            };
            i += p.len();
            Tok::Punct(p)
        };
        out.push(Token {
            tok,
            start: base + start,
            end: base + i,
            nl_before: nl,
        });
        nl = false;
    }
    out.push(Token {
        tok: Tok::Eof,
        start: base + src.len(),
        end: base + src.len(),
        nl_before: true,
    });
    Ok(out)
}

/// One escape after a backslash: the characters it stands for and the bytes it used.
fn escape(s: &str) -> Option<(Vec<char>, usize)> {
    let c = s.chars().next()?;
    let one = |ch: char| Some((vec![ch], c.len_utf8()));
    match c {
        'n' => one('\n'),
        't' => one('\t'),
        'r' => one('\r'),
        'b' => one('\u{8}'),
        'f' => one('\u{c}'),
        'v' => one('\u{b}'),
        '0' if !s[1..].starts_with(|d: char| d.is_ascii_digit()) => one('\0'),
        'x' => {
            let v = u32::from_str_radix(s.get(1..3)?, 16).ok()?;
            Some((vec![char::from_u32(v)?], 3))
        }
        'u' if !s[1..].starts_with('{') => {
            let v = u32::from_str_radix(s.get(1..5)?, 16).ok()?;
            Some((vec![char::from_u32(v)?], 5))
        }
        '\n' => Some((vec![], 1)),
        c if c.is_ascii_digit() || c == 'u' => None,
        c => one(c),
    }
}

/// An expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number.
    Num(f64),
    /// A string.
    Str(String),
    /// `true` or `false`.
    Bool(bool),
    /// A template literal: pieces around expressions (`pieces.len() == exprs.len() + 1`).
    Template(Vec<String>, Vec<Expr>),
    /// A name.
    Ident(String),
    /// `obj.prop`.
    Member(Box<Expr>, String),
    /// `f(args)`.
    Call(Box<Expr>, Vec<Expr>),
    /// A prefix operator: `-`, `+`, `!`, `~`.
    Unary(&'static str, Box<Expr>),
    /// `++`/`--`, prefix or not.
    Update(&'static str, bool, Box<Expr>),
    /// A binary operator (arithmetic, bitwise, comparison).
    Binary(&'static str, Box<Expr>, Box<Expr>),
    /// `&&` or `||`.
    Logical(&'static str, Box<Expr>, Box<Expr>),
    /// `a ? b : c`.
    Cond(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `=` or a compound assignment (`+=`, `|=`, ...), operator without the `=` (empty for `=`).
    Assign(&'static str, Box<Expr>, Box<Expr>),
    /// `a, b, c`.
    Seq(Vec<Expr>),
}

/// A statement, with its source span.
#[derive(Debug, Clone, PartialEq)]
pub struct Stmt {
    /// What it is.
    pub kind: StmtKind,
    /// Byte range in the source.
    pub span: (usize, usize),
}

/// The statements.
#[derive(Debug, Clone, PartialEq)]
pub enum StmtKind {
    /// An expression statement.
    Expr(Expr),
    /// `var`/`let`/`const` declarations: names and initial values.
    Var(Vec<(String, Option<Expr>)>),
    /// `if (c) a else b`.
    If(Expr, Box<Stmt>, Option<Box<Stmt>>),
    /// `for (init; test; update) body`.
    For(Option<Box<Stmt>>, Option<Expr>, Option<Expr>, Box<Stmt>),
    /// `while (c) body`.
    While(Expr, Box<Stmt>),
    /// `do body while (c)`.
    DoWhile(Box<Stmt>, Expr),
    /// `with (obj) body`.
    With(Expr, Box<Stmt>),
    /// `{ ... }`.
    Block(Vec<Stmt>),
    /// `break`.
    Break,
    /// `continue`.
    Continue,
    /// `return` (from `u`).
    Return(Option<Expr>),
    /// `;`.
    Empty,
}

struct Parser<'a> {
    src: &'a str,
    base: usize,
    toks: Vec<Token>,
    pos: usize,
}

/// Parses a dweet: the body of `u(t)`.
pub fn parse_program(src: &str) -> PResult<Vec<Stmt>> {
    let mut p = Parser::new(src, 0)?;
    let mut out = Vec::new();
    while !p.at_eof() {
        out.push(p.statement()?);
    }
    Ok(out)
}

impl<'a> Parser<'a> {
    fn new(src: &'a str, base: usize) -> PResult<Self> {
        Ok(Parser {
            src,
            base,
            toks: lex(src, base)?,
            pos: 0,
        })
    }

    fn peek(&self) -> &Tok {
        &self.toks[self.pos].tok
    }

    fn tok(&self) -> &Token {
        &self.toks[self.pos]
    }

    fn at_eof(&self) -> bool {
        matches!(self.peek(), Tok::Eof)
    }

    fn is(&self, p: &str) -> bool {
        matches!(self.peek(), Tok::Punct(q) if *q == p)
    }

    fn is_kw(&self, k: &str) -> bool {
        matches!(self.peek(), Tok::Ident(q) if q == k)
    }

    fn eat(&mut self, p: &str) -> bool {
        if self.is(p) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn expect(&mut self, p: &str) -> PResult<()> {
        if self.eat(p) {
            Ok(())
        } else {
            err(
                self.tok().start,
                format!("expected `{p}`, found {}", self.describe()),
            )
        }
    }

    fn describe(&self) -> String {
        let t = self.tok();
        if matches!(t.tok, Tok::Eof) {
            "the end".into()
        } else {
            let end = t.end.min(self.base + self.src.len());
            format!("`{}`", &self.src[t.start - self.base..end - self.base])
        }
    }

    /// Ends a statement: `;`, or before `}`, the end, or a line break (ASI).
    fn end_statement(&mut self) -> PResult<()> {
        if self.eat(";") || self.is("}") || self.at_eof() || self.tok().nl_before {
            return Ok(());
        }
        err(
            self.tok().start,
            format!("expected `;`, found {}", self.describe()),
        )
    }

    fn statement(&mut self) -> PResult<Stmt> {
        let start = self.tok().start;
        let kind = self.statement_kind()?;
        let end = self.toks[self.pos.saturating_sub(1)].end.max(start);
        Ok(Stmt {
            kind,
            span: (start, end),
        })
    }

    fn paren_expr(&mut self) -> PResult<Expr> {
        self.expect("(")?;
        let e = self.expression()?;
        self.expect(")")?;
        Ok(e)
    }

    fn statement_kind(&mut self) -> PResult<StmtKind> {
        if self.eat(";") {
            return Ok(StmtKind::Empty);
        }
        if self.eat("{") {
            let mut body = Vec::new();
            while !self.eat("}") {
                if self.at_eof() {
                    return err(self.tok().start, "unclosed `{`");
                }
                body.push(self.statement()?);
            }
            return Ok(StmtKind::Block(body));
        }
        let kw = match self.peek() {
            Tok::Ident(k) => k.clone(),
            _ => String::new(),
        };
        match kw.as_str() {
            "if" => {
                self.pos += 1;
                let c = self.paren_expr()?;
                let a = self.statement()?;
                let b = if self.is_kw("else") {
                    self.pos += 1;
                    Some(Box::new(self.statement()?))
                } else {
                    None
                };
                Ok(StmtKind::If(c, Box::new(a), b))
            }
            "for" => {
                self.pos += 1;
                self.expect("(")?;
                let init = if self.is(";") {
                    None
                } else {
                    let start = self.tok().start;
                    let kind = if matches!(self.peek(), Tok::Ident(k) if k == "var" || k == "let" || k == "const")
                    {
                        self.pos += 1;
                        self.declarations(true)?
                    } else {
                        StmtKind::Expr(self.expression_no_in()?)
                    };
                    if self.is_kw("in") || self.is_kw("of") {
                        return err(self.tok().start, "for-in/for-of loops");
                    }
                    Some(Box::new(Stmt {
                        kind,
                        span: (start, self.tok().start),
                    }))
                };
                self.expect(";")?;
                let test = if self.is(";") {
                    None
                } else {
                    Some(self.expression()?)
                };
                self.expect(";")?;
                let update = if self.is(")") {
                    None
                } else {
                    Some(self.expression()?)
                };
                self.expect(")")?;
                let body = self.statement()?;
                Ok(StmtKind::For(init, test, update, Box::new(body)))
            }
            "while" => {
                self.pos += 1;
                let c = self.paren_expr()?;
                Ok(StmtKind::While(c, Box::new(self.statement()?)))
            }
            "do" => {
                self.pos += 1;
                let body = self.statement()?;
                if !self.is_kw("while") {
                    return err(self.tok().start, "expected `while` after a do body");
                }
                self.pos += 1;
                let c = self.paren_expr()?;
                self.eat(";");
                Ok(StmtKind::DoWhile(Box::new(body), c))
            }
            "with" => {
                self.pos += 1;
                let o = self.paren_expr()?;
                Ok(StmtKind::With(o, Box::new(self.statement()?)))
            }
            "var" | "let" | "const" => {
                self.pos += 1;
                let d = self.declarations(false)?;
                self.end_statement()?;
                Ok(d)
            }
            "break" | "continue" => {
                self.pos += 1;
                if matches!(self.peek(), Tok::Ident(_)) && !self.tok().nl_before {
                    return err(self.tok().start, "labelled break/continue");
                }
                self.end_statement()?;
                Ok(if kw == "break" {
                    StmtKind::Break
                } else {
                    StmtKind::Continue
                })
            }
            "return" => {
                self.pos += 1;
                let v = if self.is(";") || self.is("}") || self.at_eof() || self.tok().nl_before {
                    None
                } else {
                    Some(self.expression()?)
                };
                self.end_statement()?;
                Ok(StmtKind::Return(v))
            }
            "function" | "class" | "switch" | "try" | "throw" | "async" => {
                err(self.tok().start, format!("`{kw}`"))
            }
            _ => {
                let e = self.expression()?;
                self.end_statement()?;
                Ok(StmtKind::Expr(e))
            }
        }
    }

    fn declarations(&mut self, no_in: bool) -> PResult<StmtKind> {
        let mut out = Vec::new();
        loop {
            let Tok::Ident(name) = self.peek().clone() else {
                return err(self.tok().start, "a destructuring declaration");
            };
            self.pos += 1;
            let init = if self.eat("=") {
                Some(if no_in {
                    self.assignment(true)?
                } else {
                    self.assignment(false)?
                })
            } else {
                None
            };
            out.push((name, init));
            if !self.eat(",") {
                break;
            }
        }
        Ok(StmtKind::Var(out))
    }

    fn expression(&mut self) -> PResult<Expr> {
        self.sequence(false)
    }

    fn expression_no_in(&mut self) -> PResult<Expr> {
        self.sequence(true)
    }

    fn sequence(&mut self, no_in: bool) -> PResult<Expr> {
        let first = self.assignment(no_in)?;
        if !self.is(",") {
            return Ok(first);
        }
        let mut v = vec![first];
        while self.eat(",") {
            v.push(self.assignment(no_in)?);
        }
        Ok(Expr::Seq(v))
    }

    fn assignment(&mut self, no_in: bool) -> PResult<Expr> {
        let at = self.tok().start;
        let lhs = self.conditional(no_in)?;
        let op = match self.peek() {
            Tok::Punct(p)
                if p.ends_with('=') && !matches!(*p, "==" | "===" | "!=" | "!==" | "<=" | ">=") =>
            {
                *p
            }
            Tok::Punct("=>") => return err(self.tok().start, "an arrow function"),
            _ => return Ok(lhs),
        };
        if !matches!(lhs, Expr::Ident(_) | Expr::Member(..)) {
            return err(
                at,
                "assignment to something that is not a name or a property",
            );
        }
        self.pos += 1;
        let rhs = self.assignment(no_in)?;
        let bin = &op[..op.len() - 1];
        let bin: &'static str = match bin {
            "" => "",
            "+" => "+",
            "-" => "-",
            "*" => "*",
            "/" => "/",
            "%" => "%",
            "**" => "**",
            "<<" => "<<",
            ">>" => ">>",
            ">>>" => ">>>",
            "&" => "&",
            "|" => "|",
            "^" => "^",
            _ => return err(at, format!("the `{op}` operator")),
        };
        Ok(Expr::Assign(bin, Box::new(lhs), Box::new(rhs)))
    }

    fn conditional(&mut self, no_in: bool) -> PResult<Expr> {
        let c = self.binary(0, no_in)?;
        if !self.eat("?") {
            return Ok(c);
        }
        let a = self.assignment(false)?;
        self.expect(":")?;
        let b = self.assignment(no_in)?;
        Ok(Expr::Cond(Box::new(c), Box::new(a), Box::new(b)))
    }

    fn binary_op(&self, no_in: bool) -> Option<(&'static str, u8)> {
        let op = match self.peek() {
            Tok::Punct(p) => *p,
            Tok::Ident(k) if k == "in" && !no_in => return Some(("in", 7)),
            Tok::Ident(k) if k == "instanceof" => return Some(("instanceof", 7)),
            _ => return None,
        };
        let prec = match op {
            "??" => 1,
            "||" => 1,
            "&&" => 2,
            "|" => 3,
            "^" => 4,
            "&" => 5,
            "==" | "!=" | "===" | "!==" => 6,
            "<" | ">" | "<=" | ">=" => 7,
            "<<" | ">>" | ">>>" => 8,
            "+" | "-" => 9,
            "*" | "/" | "%" => 10,
            "**" => 11,
            _ => return None,
        };
        Some((op, prec))
    }

    fn binary(&mut self, min: u8, no_in: bool) -> PResult<Expr> {
        let mut lhs = self.unary()?;
        while let Some((op, prec)) = self.binary_op(no_in) {
            if prec < min {
                break;
            }
            let at = self.tok().start;
            self.pos += 1;
            if matches!(op, "in" | "instanceof" | "??") {
                return err(at, format!("the `{op}` operator"));
            }
            // `**` is right-associative; everything else is left-associative.
            let rhs = if op == "**" {
                if matches!(lhs, Expr::Unary(..)) {
                    return err(at, "a unary operator before `**`");
                }
                self.binary(prec, no_in)?
            } else {
                self.binary(prec + 1, no_in)?
            };
            lhs = if op == "&&" || op == "||" {
                Expr::Logical(op, Box::new(lhs), Box::new(rhs))
            } else {
                Expr::Binary(op, Box::new(lhs), Box::new(rhs))
            };
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> PResult<Expr> {
        let at = self.tok().start;
        match self.peek() {
            Tok::Punct(p @ ("-" | "+" | "!" | "~")) => {
                let p = *p;
                self.pos += 1;
                Ok(Expr::Unary(p, Box::new(self.unary()?)))
            }
            Tok::Punct(p @ ("++" | "--")) => {
                let p = *p;
                self.pos += 1;
                let e = self.unary()?;
                if !matches!(e, Expr::Ident(_) | Expr::Member(..)) {
                    return err(at, "++/-- on something that is not a name");
                }
                Ok(Expr::Update(p, true, Box::new(e)))
            }
            Tok::Ident(k)
                if matches!(k.as_str(), "typeof" | "void" | "delete" | "await" | "new") =>
            {
                err(at, format!("`{k}`"))
            }
            _ => {
                let e = self.postfix()?;
                if let Tok::Punct(p @ ("++" | "--")) = self.peek() {
                    if !self.tok().nl_before {
                        let p = *p;
                        if !matches!(e, Expr::Ident(_) | Expr::Member(..)) {
                            return err(at, "++/-- on something that is not a name");
                        }
                        self.pos += 1;
                        return Ok(Expr::Update(p, false, Box::new(e)));
                    }
                }
                Ok(e)
            }
        }
    }

    fn postfix(&mut self) -> PResult<Expr> {
        let mut e = self.primary()?;
        loop {
            if self.eat(".") {
                let Tok::Ident(name) = self.peek().clone() else {
                    return err(self.tok().start, "expected a property name after `.`");
                };
                self.pos += 1;
                e = Expr::Member(Box::new(e), name);
            } else if self.is("(") {
                self.pos += 1;
                let mut args = Vec::new();
                while !self.eat(")") {
                    if self.is("...") {
                        return err(self.tok().start, "spread arguments");
                    }
                    args.push(self.assignment(false)?);
                    if !self.eat(",") {
                        self.expect(")")?;
                        break;
                    }
                }
                e = Expr::Call(Box::new(e), args);
            } else if self.is("[") {
                return err(self.tok().start, "indexing with `[...]`");
            } else if matches!(self.peek(), Tok::Template(..)) {
                return err(self.tok().start, "a tagged template");
            } else if self.is("?.") {
                return err(self.tok().start, "optional chaining");
            } else {
                return Ok(e);
            }
        }
    }

    fn primary(&mut self) -> PResult<Expr> {
        let at = self.tok().start;
        let t = self.peek().clone();
        self.pos += 1;
        match t {
            Tok::Num(v) => Ok(Expr::Num(v)),
            Tok::Str(s) => Ok(Expr::Str(s)),
            Tok::Template(pieces, srcs) => {
                let mut exprs = Vec::new();
                for (off, s) in srcs {
                    let mut p = Parser::new(&s, off)?;
                    let e = p.expression()?;
                    if !p.at_eof() {
                        return err(p.tok().start, "more after a template expression");
                    }
                    exprs.push(e);
                }
                Ok(Expr::Template(pieces, exprs))
            }
            Tok::Ident(name) => {
                if matches!(
                    name.as_str(),
                    "function"
                        | "class"
                        | "this"
                        | "null"
                        | "undefined"
                        | "true"
                        | "false"
                        | "new"
                        | "super"
                        | "import"
                ) {
                    return match name.as_str() {
                        "true" => Ok(Expr::Bool(true)),
                        "false" => Ok(Expr::Bool(false)),
                        _ => err(at, format!("`{name}`")),
                    };
                }
                if self.is("=>") {
                    return err(at, "an arrow function");
                }
                Ok(Expr::Ident(name))
            }
            Tok::Punct("(") => {
                if self.is(")") {
                    return err(at, "an arrow function");
                }
                let e = self.expression()?;
                self.expect(")")?;
                if self.is("=>") {
                    return err(at, "an arrow function");
                }
                Ok(e)
            }
            Tok::Punct("[") => err(at, "an array literal"),
            Tok::Punct("{") => err(at, "an object literal"),
            Tok::Punct("/") | Tok::Punct("/=") => err(at, "a regular expression"),
            Tok::Eof => err(at, "unexpected end"),
            Tok::Punct(p) => err(at, format!("unexpected `{p}`")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(src: &str) -> Expr {
        match parse_program(src).unwrap().remove(0).kind {
            StmtKind::Expr(e) => e,
            k => panic!("{k:?}"),
        }
    }

    #[test]
    fn precedence_and_associativity() {
        use Expr::*;
        let n = |v| Box::new(Num(v));
        assert_eq!(
            one("1+2*3"),
            Binary("+", n(1.0), Box::new(Binary("*", n(2.0), n(3.0))))
        );
        assert_eq!(
            one("2**3**2"),
            Binary("**", n(2.0), Box::new(Binary("**", n(3.0), n(2.0))))
        );
        assert_eq!(
            one("1-2-3"),
            Binary("-", Box::new(Binary("-", n(1.0), n(2.0))), n(3.0))
        );
        assert!(matches!(one("a=b=1"), Assign("", _, ref r) if matches!(**r, Assign(..))));
        assert!(matches!(one("a?b:c?d:e"), Cond(_, _, ref e) if matches!(**e, Cond(..))));
        assert!(matches!(one("a|b&c"), Binary("|", _, ref r) if matches!(**r, Binary("&", ..))));
    }

    #[test]
    fn statements_asi_and_loops() {
        let p =
            parse_program("c.width|=0,w=960\r\nfor(i=9;i--;x.fillRect(i,0,1,1))X=i\ny=2").unwrap();
        assert_eq!(p.len(), 3);
        assert!(matches!(
            p[1].kind,
            StmtKind::For(Some(_), Some(_), Some(_), _)
        ));
        assert_eq!(
            &"c.width|=0,w=960\r\nfor(i=9;i--;x.fillRect(i,0,1,1))X=i\ny=2"
                [p[2].span.0..p[2].span.1],
            "y=2"
        );
        let p =
            parse_program("with(x)for(i=0;i<9;i++){beginPath();arc(i,0,1,0,7);fill()}").unwrap();
        assert!(matches!(p[0].kind, StmtKind::With(..)));
        assert!(parse_program("a=1 b=2").is_err());
        assert_eq!(
            one("0x1F+.5e1"),
            Expr::Binary("+", Box::new(Expr::Num(31.0)), Box::new(Expr::Num(5.0)))
        );
    }

    #[test]
    fn templates_and_strings() {
        let Expr::Template(p, e) = one("`hsl(${i*9},99%,${50}%)`") else {
            panic!()
        };
        assert_eq!(p, vec!["hsl(", ",99%,", "%)"]);
        assert_eq!(e.len(), 2);
        assert_eq!(one("'a\\'b'"), Expr::Str("a'b".into()));
    }

    #[test]
    fn what_it_refuses_is_an_error_not_a_panic() {
        for src in [
            "f=(a)=>a",
            "a=[1,2]",
            "o={a:1}",
            "a=/x/g",
            "function f(){}",
            "new Image",
            "a[0]=1",
            "for(k in o);",
            "a=`x${`y`}`",
            "eval(unescape(escape`x`))",
            "'unterminated",
            "((",
        ] {
            assert!(parse_program(src).is_err(), "{src}");
        }
    }
}
