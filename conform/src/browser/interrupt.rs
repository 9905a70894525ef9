//! Ctrl-C and SIGTERM while a browser runs. Chromium has its own process group (so that
//! it can be killed as a whole), so a terminal's Ctrl-C reaches only phongkit: while a
//! [`Guard`] lives, SIGINT and SIGTERM set a flag that the browser's waits poll, and the
//! browser is killed by its `Drop` on the way out. With no guard alive, the signal
//! does what it did before.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// The live guards, and the handlers the first one replaced.
static GUARDS: Mutex<(usize, Option<[libc::sighandler_t; 2]>)> = Mutex::new((0, None));

const SIGNALS: [libc::c_int; 2] = [libc::SIGINT, libc::SIGTERM];

extern "C" fn on_signal(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Catches SIGINT and SIGTERM while it lives.
pub(super) struct Guard;

impl Guard {
    pub fn new() -> Guard {
        let mut guards = GUARDS.lock().unwrap_or_else(|e| e.into_inner());
        if guards.0 == 0 {
            let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
            guards.1 = Some(SIGNALS.map(|s| unsafe { libc::signal(s, handler) }));
        }
        guards.0 += 1;
        Guard
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        let mut guards = GUARDS.lock().unwrap_or_else(|e| e.into_inner());
        guards.0 -= 1;
        if guards.0 == 0
            && let Some(previous) = guards.1.take()
        {
            for (s, h) in SIGNALS.into_iter().zip(previous) {
                // SAFETY: restores the handler that was installed before the first guard.
                unsafe { libc::signal(s, h) };
            }
        }
    }
}

/// Whether SIGINT or SIGTERM arrived while a guard lived.
pub(super) fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}
