/* Included first into QuickJS's C files (.cargo/config.toml: CPATH and CFLAGS="-include ..."),
 * so that QuickJS's one call of the C library's pow, in js_math_pow (the `**` operator, `**=`
 * and the constant folding of `a ** b`), calls dweet_js_pow (src/js/pow.rs) instead, which
 * applies the Math profile of the engine running on the thread. <math.h> comes first, so its
 * own declaration of pow is left alone and later includes of it change nothing. Cargo does not
 * track this file: after editing it, `cargo clean -p rquickjs-sys`. */
#ifndef DWEET_POW_HOOK_H
#define DWEET_POW_HOOK_H
#include <math.h>
double dweet_js_pow(double x, double y);
#define pow dweet_js_pow
#endif
