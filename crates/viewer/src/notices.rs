//! What the viewer says without being asked, as one typed queue: what was done (a file saved, a run opened),
//! what was refused and why (a value out of range, a file that does not read), and the events that fired.
//! Everything the viewer and its hosts say goes through it; the corner of the scene shows the newest, the
//! page's `mecanumStatus()` reports it. What the run itself calls for (it ended, the robot is lost) is
//! computed each frame instead (`notice.rs`).

use std::collections::VecDeque;
use std::path::PathBuf;

/// What kind of thing was said.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Something done as asked (a file saved, a run opened, a sweep point applied).
    Done,
    /// Something asked for and not done, and why (a refused value, a file that does not read).
    Refused,
    /// A scheduled event fired (shown for a few simulated seconds).
    Event,
}

/// One thing said.
#[derive(Debug, Clone, PartialEq)]
pub struct Said {
    /// Its kind.
    pub kind: Kind,
    /// What it says, in the words shown.
    pub text: String,
    /// The file it is about, when there is one (shown whole, so that a path can be copied).
    pub path: Option<PathBuf>,
    /// The simulated time it was said at, s.
    pub at_s: f64,
    /// Its place in the order of things said (the newest is the largest).
    pub serial: u64,
}

/// The queue: the newest few things said.
#[derive(Debug, Clone, Default)]
pub struct Notices {
    said: VecDeque<Said>,
    serial: u64,
    /// Messages up to this serial no longer stand (see [`Notices::hush`]).
    hushed: u64,
}

/// Most things kept (the corner shows the newest message and the newest events).
const KEPT: usize = 16;

impl Notices {
    /// Says `text` of `kind` at simulated time `at_s`.
    pub fn say(&mut self, kind: Kind, text: impl Into<String>, at_s: f64) {
        self.say_about(kind, text, None, at_s);
    }

    /// Says `text` of `kind` about the file `path`.
    pub fn say_about(
        &mut self,
        kind: Kind,
        text: impl Into<String>,
        path: Option<PathBuf>,
        at_s: f64,
    ) {
        self.serial += 1;
        self.said.push_back(Said {
            kind,
            text: text.into(),
            path,
            at_s,
            serial: self.serial,
        });
        while self.said.len() > KEPT {
            self.said.pop_front();
        }
    }

    /// Says what was done.
    pub fn done(&mut self, text: impl Into<String>, at_s: f64) {
        self.say(Kind::Done, text, at_s);
    }

    /// Says what was refused, and why.
    pub fn refused(&mut self, text: impl Into<String>, at_s: f64) {
        self.say(Kind::Refused, text, at_s);
    }

    /// What was said so far no longer stands (a refused value was replaced by one taken): no message shows
    /// until the next is said. Events are kept.
    pub fn hush(&mut self) {
        self.hushed = self.serial;
    }

    /// The newest message (an event's notice aside) that still stands, if any.
    pub fn latest(&self) -> Option<&Said> {
        self.said
            .iter()
            .rev()
            .find(|s| s.kind != Kind::Event)
            .filter(|s| s.serial > self.hushed)
    }

    /// The newest message's text, or "" (what the page's status reports, and the tests read).
    pub fn text(&self) -> &str {
        self.latest().map_or("", |s| s.text.as_str())
    }

    /// The events said after simulated time `after_s` and up to `until_s`, the newest `most`, oldest first.
    pub fn events_in(&self, after_s: f64, until_s: f64, most: usize) -> Vec<&Said> {
        let mut events: Vec<&Said> = self
            .said
            .iter()
            .filter(|s| s.kind == Kind::Event && s.at_s > after_s && s.at_s <= until_s)
            .collect();
        let older = events.len().saturating_sub(most);
        events.drain(..older);
        events
    }

    /// Forgets everything said (a new scenario, or a run opened).
    pub fn clear(&mut self) {
        self.said.clear();
    }

    /// Forgets what was said after simulated time `t_s` (the timeline continues from an earlier moment).
    pub fn forget_after(&mut self, t_s: f64) {
        self.said.retain(|s| s.at_s <= t_s || s.kind != Kind::Event);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_newest_message_and_the_newest_events_are_what_is_shown() {
        let mut n = Notices::default();
        assert_eq!(n.text(), "");
        n.done("saved a.toml", 1.0);
        n.say(Kind::Event, "push", 2.0);
        assert_eq!(n.text(), "saved a.toml", "an event is not the message");
        n.refused("no such file", 2.5);
        assert_eq!(n.latest().map(|s| s.kind), Some(Kind::Refused));
        for k in 0..10 {
            n.say(Kind::Event, format!("push {k}"), 3.0 + f64::from(k));
        }
        let shown: Vec<&str> = n
            .events_in(8.0, 20.0, 3)
            .iter()
            .map(|s| s.text.as_str())
            .collect();
        assert_eq!(shown, ["push 7", "push 8", "push 9"]);
        assert!(n.said.len() <= KEPT);
        let at_9_5: Vec<&str> = n
            .events_in(8.0, 9.5, 3)
            .iter()
            .map(|s| s.text.as_str())
            .collect();
        assert_eq!(at_9_5, ["push 6"], "none after the moment shown");
        n.forget_after(5.0);
        assert!(n.events_in(5.0, 20.0, 10).is_empty());
        assert_eq!(n.latest().map(|s| s.text.as_str()), Some("no such file"));
        n.hush();
        assert_eq!(n.text(), "", "a hushed message no longer shows");
        n.done("saved b.toml", 6.0);
        assert_eq!(n.text(), "saved b.toml");
    }
}
