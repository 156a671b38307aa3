//! The presets the page offers, embedded at build time: each one's name, the words
//! of its menu entry and lead, and its file in `scenarios/`. The page's catalog
//! lists them; a lesson's set-up names one.

/// A preset shipped in `scenarios/`, embedded at build time: its name, the plain
/// sentence the page leads with (what it shows and what to try; the note in its
/// file follows behind "more"), the short label of its menu entry (the preset's
/// title is the entry's tooltip) and its file.
pub struct Shipped {
    pub name: &'static str,
    pub lead: &'static str,
    pub menu: &'static str,
    pub json: &'static str,
}

/// In the order of the page's menus: a plant's first is the one it opens on.
pub const PRESETS: [Shipped; 8] = [
    Shipped {
        name: "kappa-c",
        lead: "All five schemes track the paper's arm for 40 s: change a gain or a bound and watch the charts follow.",
        menu: "kappa-c: all five schemes run",
        json: include_str!("../../scenarios/kappa-c.json"),
    },
    Shipped {
        name: "paper-printed",
        lead: "As printed, the direct and indirect schemes break down within about 0.2 s: see where they stop, then try a smaller q(0) or a larger κ_c.",
        menu: "paper-printed: as printed",
        json: include_str!("../../scenarios/paper-printed.json"),
    },
    Shipped {
        name: "gentle-start",
        lead: "With a quarter of the printed initial error the constrained schemes settle within a fraction of a second: tick DAMWOOC and IAMWOOC to compare.",
        menu: "gentle-start: a small first error",
        json: include_str!("../../scenarios/gentle-start.json"),
    },
    Shipped {
        name: "vessel-figure-eight",
        lead: "A model ship follows a figure of eight once a minute under all five schemes: play the animation, or lower the force limits and see which copes.",
        menu: "vessel-figure-eight: all run",
        json: include_str!("../../scenarios/vessel-figure-eight.json"),
    },
    Shipped {
        name: "vessel-at-rest",
        lead: "Starting at rest with the model ship's small force limits, the constrained schemes break down within 1.5 s: see when they stop, then raise the force limits.",
        menu: "vessel-at-rest: from rest",
        json: include_str!("../../scenarios/vessel-at-rest.json"),
    },
    Shipped {
        name: "nlink-3",
        lead: "An arm of three links follows a wave along its joints under all five schemes: watch the chain move, then add links with the plant menu.",
        menu: "nlink-3: all five schemes run",
        json: include_str!("../../scenarios/nlink-3.json"),
    },
    Shipped {
        name: "nlink-4",
        lead: "Four links, the same reach and mass as the paper's arm: all five schemes run the 40 s; compare the joints' errors, tip to base.",
        menu: "nlink-4: all five schemes run",
        json: include_str!("../../scenarios/nlink-4.json"),
    },
    Shipped {
        name: "nlink-6",
        lead: "Six links: all five schemes still run, but at about 35.5 s the indirect law's Nussbaum gain N(ζ) jumps to about −1500; set the joints' viscous damping to 0 and see which laws stop.",
        menu: "nlink-6: all five schemes run",
        json: include_str!("../../scenarios/nlink-6.json"),
    },
];

/// The shipped preset called `name`.
pub fn shipped(name: &str) -> Option<&'static Shipped> {
    PRESETS.iter().find(|p| p.name == name)
}

/// Every shipped preset's name, for messages: "kappa-c, paper-printed, …".
pub fn names() -> String {
    PRESETS.map(|p| p.name).join(", ")
}
