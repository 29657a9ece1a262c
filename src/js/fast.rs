//! Native methods for the context calls dweets make most (`arc`, `fillRect`, `clearRect`,
//! `strokeRect`, `rect`, `moveTo`, `lineTo`, `beginPath`, `closePath`, `translate`, `scale`,
//! `rotate`): the prototype's function is the Rust function itself, with no JavaScript wrapper
//! in between.
//!
//! Each does what its wrapper in context.js did, in the same order: `this` must be the page's
//! context (else Chrome's `TypeError: Illegal invocation`), too few arguments throw Chrome's
//! `TypeError`, then each argument is converted with ToNumber (`JS_ToFloat64`, which is what
//! `+v` does, `valueOf` included), and only then is the canvas borrowed and drawn on. What
//! changes is the cost: a wrapper allocated an `arguments` object and made three calls per call.
//! The functions are native, so `x.fillRect.toString()` reads `[native code]`, as in Chrome,
//! and their `length` is the count of required arguments, as in Chrome.

use super::host::HostRef;
use super::profile::{CallClass, Probe};
use crate::canvas::Context;
use rquickjs::function::{Rest, This};
use rquickjs::{Coerced, Ctx, Exception, FromJs, Function, Object, Result, Value};
use std::cell::Cell;
use std::rc::Rc;

/// The identity of the page's context object `x`, set once by context.js (`N.setOwner(X)`).
pub type Owner = Rc<Cell<usize>>;

fn identity(v: &Value<'_>) -> usize {
    if v.is_object() {
        // SAFETY: reading the pointer of an object value; it is only compared, never followed.
        unsafe { v.as_raw().u.ptr as usize }
    } else {
        0
    }
}

/// ToNumber, as `+v` does.
#[inline]
fn number<'js>(ctx: &Ctx<'js>, v: &Value<'js>) -> Result<f64> {
    match v.as_number() {
        Some(n) => Ok(n),
        None => Ok(Coerced::<f64>::from_js(ctx, v.clone())?.0),
    }
}

/// Adds `setOwner` and the native methods (named `fast_NAME`) to the table `n`.
pub fn install<'js>(
    ctx: &Ctx<'js>,
    n: &Object<'js>,
    host: &HostRef,
    probe: &Rc<Probe>,
) -> Result<()> {
    let owner: Owner = Rc::default();
    {
        let owner = owner.clone();
        n.set(
            "setOwner",
            Function::new(ctx.clone(), move |v: Value<'js>| owner.set(identity(&v)))?,
        )?;
    }
    type Body = fn(&mut Context, &[f64]);
    let methods: [(&'static str, usize, Body); 11] = [
        ("fillRect", 4, |x, v| x.fill_rect(v[0], v[1], v[2], v[3])),
        ("clearRect", 4, |x, v| x.clear_rect(v[0], v[1], v[2], v[3])),
        ("strokeRect", 4, |x, v| {
            x.stroke_rect(v[0], v[1], v[2], v[3])
        }),
        ("rect", 4, |x, v| x.rect(v[0], v[1], v[2], v[3])),
        ("moveTo", 2, |x, v| x.move_to(v[0], v[1])),
        ("lineTo", 2, |x, v| x.line_to(v[0], v[1])),
        ("translate", 2, |x, v| x.translate(v[0], v[1])),
        ("scale", 2, |x, v| x.scale(v[0], v[1])),
        ("rotate", 1, |x, v| x.rotate(v[0])),
        ("beginPath", 0, |x, _| x.begin_path()),
        ("closePath", 0, |x, _| x.close_path()),
    ];
    for (name, need, body) in methods {
        let (h, p, owner) = (host.clone(), probe.clone(), owner.clone());
        let f = Function::new(
            ctx.clone(),
            move |ctx: Ctx<'js>, this: This<Value<'js>>, args: Rest<Value<'js>>| -> Result<()> {
                if identity(&this.0) != owner.get() || owner.get() == 0 {
                    return Err(Exception::throw_type(&ctx, "Illegal invocation"));
                }
                let args = &args.0;
                if args.len() < need {
                    return Err(Exception::throw_type(
                        &ctx,
                        &format!(
                            "Failed to execute '{name}' on 'CanvasRenderingContext2D': {need} argument{} required, but only {} present.",
                            if need > 1 { "s" } else { "" },
                            args.len()
                        ),
                    ));
                }
                let mut v = [0.0f64; 4];
                for (i, a) in args.iter().take(need).enumerate() {
                    v[i] = number(&ctx, a)?;
                }
                let started = p.start();
                body(&mut h.borrow_mut().x, &v[..need]);
                p.end(CallClass::Method, started);
                Ok(())
            },
        )?
        .with_name(name)?
        .with_length(need)?;
        n.set(format!("fast_{name}"), f)?;
    }
    install_arc(ctx, n, host, probe, &owner)
}

/// The global key of support.js's `domError`, for the natives that throw a DOMException: a
/// name no dweet uses, defined non-enumerable and read-only by driver.js.
pub const DOM_ERROR_KEY: &str = "\u{0}dweetDomError";

/// `arc(x, y, r, a0, a1, ccw)`: five numbers and a boolean; a negative finite radius throws
/// Chrome's IndexSizeError, as the wrapper did.
fn install_arc<'js>(
    ctx: &Ctx<'js>,
    n: &Object<'js>,
    host: &HostRef,
    probe: &Rc<Probe>,
    owner: &Owner,
) -> Result<()> {
    let (h, p, owner) = (host.clone(), probe.clone(), owner.clone());
    let f = Function::new(
        ctx.clone(),
        move |ctx: Ctx<'js>, this: This<Value<'js>>, args: Rest<Value<'js>>| -> Result<()> {
            if identity(&this.0) != owner.get() || owner.get() == 0 {
                return Err(Exception::throw_type(&ctx, "Illegal invocation"));
            }
            let args = &args.0;
            if args.len() < 5 {
                return Err(Exception::throw_type(
                    &ctx,
                    &format!(
                        "Failed to execute 'arc' on 'CanvasRenderingContext2D': 5 arguments required, but only {} present.",
                        args.len()
                    ),
                ));
            }
            let mut v = [0.0f64; 5];
            for (i, a) in args.iter().take(5).enumerate() {
                v[i] = number(&ctx, a)?;
            }
            let ccw = match args.get(5) {
                Some(a) => Coerced::<bool>::from_js(&ctx, a.clone())?.0,
                None => false,
            };
            if v.iter().all(|n| n.is_finite()) && v[2] < 0.0 {
                let msg = format!(
                    "Failed to execute 'arc' on 'CanvasRenderingContext2D': The radius provided ({}) is negative.",
                    crate::jsnum::js_number_to_string(v[2])
                );
                let make: Function = ctx.globals().get(DOM_ERROR_KEY)?;
                let e: Value = make.call(("IndexSizeError", msg))?;
                return Err(ctx.throw(e));
            }
            let started = p.start();
            h.borrow_mut().x.arc(v[0], v[1], v[2], v[3], v[4], ccw);
            p.end(CallClass::Method, started);
            Ok(())
        },
    )?
    .with_name("arc")?
    .with_length(5)?;
    n.set("fast_arc", f)
}
