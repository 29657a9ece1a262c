//! The winit application handler: turns window events into [`Session`] calls and presents the
//! canvas through softbuffer.
//!
//! It follows winit's and softbuffer's examples: the window and its surface are created in
//! `resumed` and dropped in `suspended`, each event is a short match arm that records intent,
//! frames run in `RedrawRequested`, and pacing is set in `about_to_wait` with
//! `ControlFlow::WaitUntil(next due frame)`. A window of size 0 (minimised) skips `resize` and
//! `present`, which softbuffer cannot do at size 0, and calls no `u`, as a hidden browser tab
//! gets no animation frames.

use super::keys::{action_for, Action};
use super::pacing::EARLY_SLACK;
use super::present;
use super::session::Session;
use crate::event::Event;
use anyhow::{anyhow, Result};
use softbuffer::Surface;
use std::num::NonZeroU32;
use std::rc::Rc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::{LogicalSize, PhysicalSize};
use winit::event::{ElementState, KeyEvent, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, OwnedDisplayHandle};
use winit::window::{Fullscreen, Window, WindowId};

/// The window's first size, in logical pixels: half of the site's 1920x1080.
pub const INITIAL_SIZE: LogicalSize<f64> = LogicalSize::new(960.0, 540.0);

/// The fastest the title is rewritten while running (it carries `t`, so it changes each frame).
pub const TITLE_PERIOD: Duration = Duration::from_millis(100);

/// Where the window host sends its [`Event`]s (the `dweet` binary prints them).
pub struct EventSink(pub Box<dyn FnMut(Event)>);

impl std::fmt::Debug for EventSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EventSink")
    }
}

/// The live window host: the session, and the window once it exists.
#[derive(Debug)]
pub struct App {
    session: Session,
    sink: EventSink,
    view: Option<View>,
    failure: Option<anyhow::Error>,
    title: String,
    title_at: Option<Instant>,
    redraw_pending: bool,
    /// Mouse buttons held, as `MouseEvent.buttons`.
    buttons: u8,
    /// The last cursor position, in window pixels.
    cursor: (f64, f64),
    /// Recording and reloading ([`super::live`]), when the caller plugged them in.
    hooks: Option<(super::live::LiveHooks, String)>,
}

/// The window and what draws into it.
#[derive(Debug)]
struct View {
    /// Dropped before `window`, which it draws into.
    surface: Surface<OwnedDisplayHandle, Rc<Window>>,
    window: Rc<Window>,
    /// The surface's size ([`present::buffer_size`]); `None` while the window has no area
    /// (minimised).
    size: Option<(NonZeroU32, NonZeroU32)>,
    /// Draws frames, keeping its frame pixmap between them.
    presenter: present::Presenter,
}

impl App {
    /// A host for `session` that sends its events to `sink`; the window opens when the event
    /// loop resumes.
    pub fn new(session: Session, sink: EventSink) -> Self {
        App {
            session,
            sink,
            view: None,
            failure: None,
            title: String::new(),
            title_at: None,
            redraw_pending: false,
            buttons: 0,
            cursor: (0.0, 0.0),
            hooks: None,
        }
    }

    /// Plugs in recording events and reloads.
    pub fn set_hooks(&mut self, hooks: super::live::LiveHooks, name: &str) {
        self.hooks = Some((hooks, name.to_string()));
    }

    /// Passes a mouse event to the dweet, at the cursor's place within the shown 16:9 frame.
    fn pointer(&mut self, kind: crate::program::PointerKind, button: u8) {
        let Some(view) = &self.view else { return };
        let size = view.window.inner_size();
        let Some((fx, fy, _, _)) = crate::display::letterbox(size.width, size.height) else {
            return;
        };
        let event = crate::program::PointerEvent {
            kind,
            x: self.cursor.0 - fx as f64,
            y: self.cursor.1 - fy as f64,
            button,
            buttons: self.buttons,
        };
        self.session.pointer(&event);
        if self.session.paused() {
            self.request_redraw(); // a handler may have drawn
        }
    }

    fn mouse_input(&mut self, state: ElementState, button: MouseButton) {
        let (b, bit) = match button {
            MouseButton::Left => (0, 1),
            MouseButton::Middle => (1, 4),
            MouseButton::Right => (2, 2),
            MouseButton::Back => (3, 8),
            MouseButton::Forward => (4, 16),
            MouseButton::Other(_) => return,
        };
        let kind = if state == ElementState::Pressed {
            self.buttons |= bit;
            crate::program::PointerKind::Down
        } else {
            self.buttons &= !bit;
            crate::program::PointerKind::Up
        };
        self.pointer(kind, b);
    }

    /// What the run ended with: an error if the window could not be made or drawn.
    pub fn finish(self) -> Result<()> {
        match self.failure {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, err: anyhow::Error) {
        self.failure.get_or_insert(err);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<View> {
        let attrs = Window::default_attributes()
            .with_title(self.session.title())
            .with_inner_size(INITIAL_SIZE);
        let window = Rc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| anyhow!("cannot create the window: {e}"))?,
        );
        let context = softbuffer::Context::new(event_loop.owned_display_handle())
            .map_err(|e| anyhow!("cannot draw into the window (softbuffer): {e}"))?;
        let surface = Surface::new(&context, window.clone())
            .map_err(|e| anyhow!("cannot draw into the window (softbuffer): {e}"))?;
        let mut view = View {
            surface,
            window,
            size: None,
            presenter: present::Presenter::new(),
        };
        view.resize(view.window.inner_size())?;
        Ok(view)
    }

    fn request_redraw(&mut self) {
        if let Some(view) = &self.view {
            if !self.redraw_pending {
                view.window.request_redraw();
                self.redraw_pending = true;
            }
        }
    }

    fn key(&mut self, event: &KeyEvent) {
        let Some(action) = action_for(&event.logical_key, event.physical_key) else {
            return;
        };
        if event.repeat && !action.repeats() {
            return;
        }
        match action {
            Action::ToggleFullscreen => {
                if let Some(view) = &self.view {
                    let on = view.window.fullscreen().is_none();
                    view.window
                        .set_fullscreen(on.then_some(Fullscreen::Borderless(None)));
                }
            }
            _ => self.session.push(action),
        }
        self.request_redraw();
    }

    fn resized(&mut self, size: PhysicalSize<u32>) {
        let Some(view) = &mut self.view else { return };
        let was_hidden = view.size.is_none();
        if let Err(e) = view.resize(size) {
            (self.sink.0)(Event::HostError(format!("{e:#}")));
        }
        if was_hidden && view.size.is_some() {
            self.session.reset_pacing(); // back from a minimise: time away is not owed
        }
        self.request_redraw();
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        self.redraw_pending = false;
        let Some(visible) = self.view.as_ref().map(|v| v.size.is_some()) else {
            return; // a redraw before `resumed` or after `suspended`: nothing to draw into
        };
        if let Some((w, h)) = self.view.as_ref().and_then(|v| v.size) {
            if let Some((_, _, fw, _)) = crate::display::letterbox(w.get(), h.get()) {
                self.session.set_view_width(fw);
            }
        }
        let now = Instant::now();
        let had_keys = self.session.has_queued();
        let done = self.session.frame(now, visible);
        if let Some(view) = &mut self.view {
            if let Err(e) = view.present(self.session.runner().context()) {
                return self.fail(event_loop, e);
            }
        }
        self.session.shown(Instant::now());
        for e in self.session.take_events() {
            (self.sink.0)(e);
        }
        self.update_title(had_keys || done.calls == 0);
        if done.more_queued {
            self.request_redraw();
        }
    }

    fn update_title(&mut self, now_please: bool) {
        let Some(view) = &self.view else { return };
        let title = self.session.title();
        let due = self.title_at.is_none_or(|at| at.elapsed() >= TITLE_PERIOD);
        if title != self.title && (now_please || due || self.session.paused()) {
            view.window.set_title(&title);
            self.title = title;
            self.title_at = Some(Instant::now());
        }
    }
}

impl View {
    /// Follows a new window size; a zero side hides the canvas until the next resize, and a
    /// huge window gets a buffer capped in size ([`present::buffer_size`]).
    fn resize(&mut self, size: PhysicalSize<u32>) -> Result<()> {
        self.size = match present::buffer_size(size.width, size.height) {
            Some((w, h)) => {
                self.surface
                    .resize(w, h)
                    .map_err(|e| anyhow!("cannot resize the window's buffer to {w}x{h}: {e}"))?;
                Some((w, h))
            }
            None => None,
        };
        Ok(())
    }

    /// Shows the site's 16:9 view of the canvas, letterboxed over white (see [`present`]).
    fn present(&mut self, x: &crate::Context) -> Result<()> {
        let Some((w, h)) = self.size else {
            return Ok(()); // minimised: nothing to show
        };
        let mut buffer = self
            .surface
            .buffer_mut()
            .map_err(|e| anyhow!("cannot get the window's buffer: {e}"))?;
        if buffer.len() != w.get() as usize * h.get() as usize {
            return Ok(()); // a resize is on its way; draw at the new size
        }
        self.presenter.draw(x, &mut buffer, w.get(), h.get());
        self.window.pre_present_notify();
        buffer
            .present()
            .map_err(|e| anyhow!("cannot show the frame in the window: {e}"))
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.view.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(view) => {
                self.view = Some(view);
                self.request_redraw();
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn suspended(&mut self, _event_loop: &ActiveEventLoop) {
        self.view = None;
        self.redraw_pending = false;
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => self.session.quit(),
            WindowEvent::Resized(size) => self.resized(size),
            WindowEvent::KeyboardInput {
                event,
                is_synthetic: false,
                ..
            } if event.state == ElementState::Pressed => self.key(&event),
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x, position.y);
                self.pointer(crate::program::PointerKind::Move, 0);
            }
            WindowEvent::MouseInput { state, button, .. } => self.mouse_input(state, button),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let mut poll_again = None;
        let mut swapped = false;
        if let Some((hooks, name)) = &mut self.hooks {
            swapped = hooks.poll(&mut self.session, name);
            if hooks.reload.is_some() {
                poll_again = Some(Instant::now() + super::live::POLL);
            }
        }
        if swapped || self.session.title() != self.title {
            if swapped {
                self.request_redraw();
            }
            if swapped || self.session.paused() {
                self.update_title(true);
            }
        }
        if self.session.should_quit() || self.failure.is_some() {
            if self.session.recording() {
                self.session.toggle_recording(); // write what was recorded
            }
            for e in self.session.take_events() {
                (self.sink.0)(e);
            }
            (self.sink.0)(self.session.finished());
            return event_loop.exit();
        }
        for e in self.session.take_events() {
            (self.sink.0)(e);
        }
        let visible = self.view.as_ref().is_some_and(|v| v.size.is_some());
        if self.session.has_queued() {
            self.request_redraw();
        }
        let flow = match self.session.next_due() {
            Some(due) if visible && !self.redraw_pending => {
                if due <= Instant::now() + EARLY_SLACK {
                    self.request_redraw();
                    ControlFlow::Wait
                } else {
                    ControlFlow::WaitUntil(due)
                }
            }
            _ => ControlFlow::Wait, // a redraw is coming, or nothing is scheduled
        };
        // With a watcher plugged in, wake up now and then to look for a new dweet.
        let flow = match (flow, poll_again) {
            (ControlFlow::Wait, Some(at)) => ControlFlow::WaitUntil(at),
            (ControlFlow::WaitUntil(due), Some(at)) => ControlFlow::WaitUntil(due.min(at)),
            (f, _) => f,
        };
        event_loop.set_control_flow(flow);
    }
}
