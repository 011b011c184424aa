//! The editor's commands: the palette (Ctrl+K) finds and runs them, their shortcuts run them
//! (the one with more modifiers wins), Help › Shortcuts lists every one that has keys.

mod common;

use blossom_app::document::{Theme, Workspace};
use blossom_app::gui::FileDialogKind;
use blossom_app::gui::command::Command;
use common::harness;
use eframe::egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable;

#[test]
fn the_palette_finds_a_command_by_a_few_letters_and_enter_runs_it() {
    let mut h = harness();
    assert_eq!(h.state().doc.view.theme, Theme::Dark);
    h.key_press_modifiers(Modifiers::COMMAND, Key::K);
    h.run();
    assert!(h.state().palette.is_some(), "Ctrl+K opens the palette");
    h.get_by_label("Command:").type_text("light");
    h.run();
    assert_eq!(h.state().palette_matches(), vec![Command::LightTheme]);
    h.key_press(Key::Enter);
    h.run();
    h.run();
    assert_eq!(h.state().doc.view.theme, Theme::Light);
    assert!(
        h.state().palette.is_none(),
        "running a command closes the palette"
    );
}

#[test]
fn the_palette_moves_with_the_arrows_and_escape_closes_it_doing_nothing() {
    let mut h = harness();
    h.key_press_modifiers(Modifiers::COMMAND, Key::K);
    h.run();
    h.get_by_label("Command:").type_text("view");
    h.run();
    let found = h.state().palette_matches();
    assert!(found.contains(&Command::Triangles), "{found:?}");
    // Down to the triangles workspace, then Esc: nothing runs.
    let k = found.iter().position(|c| *c == Command::Triangles).unwrap();
    for _ in 0..k {
        h.key_press(Key::ArrowDown);
        h.run();
    }
    assert_eq!(h.state().palette.as_ref().unwrap().chosen, k);
    h.key_press(Key::Escape);
    h.run();
    assert!(h.state().palette.is_none());
    assert_eq!(h.state().doc.view.workspace, Workspace::Composition);
    assert!(
        h.state().selection.is_none() && !h.state().history().can_undo(),
        "Esc in the palette is not Edit › Clear selection of the document"
    );
}

#[test]
fn names_match_before_descriptions_and_words_by_their_beginnings() {
    use blossom_app::gui::command::match_rank;
    assert_eq!(match_rank(Command::LightTheme, "the"), Some(0), "theme");
    assert_eq!(
        match_rank(Command::New, "the"),
        Some(1),
        "the default surface"
    );
    assert_eq!(
        match_rank(Command::ExportCad, "view"),
        None,
        "no word begins with view"
    );
    assert_eq!(match_rank(Command::ToggleLabels, "view lab"), Some(0));
    assert_eq!(match_rank(Command::Save, ""), Some(0));
    let mut h = harness();
    h.state_mut().palette = Some(Default::default());
    h.state_mut().palette.as_mut().unwrap().query = "the".into();
    let found = h.state().palette_matches();
    assert_eq!(&found[..2], &[Command::DarkTheme, Command::LightTheme]);
    assert!(found.len() > 2, "the descriptions' matches follow");
}

#[test]
fn disabled_commands_are_not_offered_and_do_not_run() {
    let mut h = harness();
    assert!(!h.state().history().can_undo());
    assert!(!h.state().command_enabled(Command::Undo));
    h.state_mut().palette = Some(Default::default());
    h.state_mut().palette.as_mut().unwrap().query = "undo".into();
    h.run();
    assert!(!h.state().palette_matches().contains(&Command::Undo));
}

#[test]
fn shortcuts_with_more_modifiers_win_save_as_and_redo() {
    let mut h = harness();
    h.key_press_modifiers(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::S);
    h.run();
    let kind = h.state().file_dialog.as_ref().map(|d| d.kind);
    assert_eq!(kind, Some(FileDialogKind::SaveAs));
    h.key_press(Key::Escape);
    h.run();
    assert!(h.state().file_dialog.is_none(), "Esc closes the dialog");
    // An edit, then Ctrl+Z undoes it and Ctrl+Shift+Z (not Ctrl+Z) redoes it.
    let before = h.state().doc.clone();
    h.state_mut()
        .click_domain(blossom::glam::DVec2::new(0.5, 0.5), false);
    h.run();
    let after = h.state().doc.clone();
    assert_ne!(after, before);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().doc, before);
    h.key_press_modifiers(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
    h.run();
    assert_eq!(h.state().doc, after);
}

#[test]
fn help_shortcuts_lists_every_command_with_keys() {
    let mut h = harness();
    h.state_mut().run_command(Command::Shortcuts);
    h.run();
    for &c in Command::ALL.iter().filter(|c| !c.shortcuts().is_empty()) {
        let line = format!("{} › {}: {}", c.menu(), c.label(), c.tooltip());
        assert!(
            h.query_by_label(&line).is_some(),
            "Help › Shortcuts misses {line:?}"
        );
    }
    h.get_by_label("Ctrl+K");
}

#[test]
fn every_command_is_in_its_menu() {
    for menu in ["File", "Edit", "View", "Help"] {
        let mut h = harness();
        h.get_by_label(menu).click();
        h.run();
        for &c in Command::ALL.iter().filter(|c| c.menu() == menu) {
            let found: Vec<String> = h
                .query_all_by_label_contains(c.label())
                .map(|n| format!("{n:?}"))
                .collect();
            assert!(!found.is_empty(), "{menu} › {} is missing", c.label());
        }
    }
}

/// The palette also opens example scenes by a word of their title or file name, after the
/// commands; Enter on one opens it as an untitled copy.
#[test]
fn the_palette_opens_an_example_by_name() {
    let mut h = harness();
    h.key_press_modifiers(Modifiers::COMMAND, Key::K);
    h.run();
    assert!(
        h.state_mut().palette_examples().is_empty(),
        "no examples for an empty query"
    );
    h.get_by_label("Command:").type_text("morgan");
    h.run();
    let commands = h.state().palette_matches();
    let examples = h.state_mut().palette_examples();
    assert_eq!(examples.len(), 1, "{examples:?}");
    assert!(examples[0].1.ends_with("theorem11-morgan-scott.json"));
    assert!(
        h.query_by_label_contains("File › Examples › Theorem 11")
            .is_some()
    );
    // Enter on the example (below the commands, if any match).
    for _ in 0..commands.len() {
        h.key_press(Key::ArrowDown);
        h.run();
    }
    h.key_press(Key::Enter);
    h.run();
    h.run();
    assert!(h.state().palette.is_none());
    assert!(
        h.state().doc.title.contains("Morgan–Scott"),
        "{}",
        h.state().doc.title
    );
    assert!(h.state().path.is_none(), "an untitled copy");
}

/// The Workspace menu holds the commands of the workspace shown, and only those.
#[test]
fn each_workspace_menu_holds_its_own_commands() {
    for w in [Workspace::Composition, Workspace::Ffd, Workspace::Triangles] {
        let mut h = harness();
        h.state_mut().doc.view.workspace = w;
        h.run();
        h.get_by_label("Workspace").click();
        h.run();
        for &c in Command::ALL.iter().filter(|c| c.menu() == "Workspace") {
            let shown = h.query_all_by_label_contains(c.label()).next().is_some();
            assert_eq!(shown, c.workspace() == Some(w), "{w:?}: {}", c.label());
        }
    }
}

/// A panel's action is a command too: the palette finds "elevate u", Enter raises the
/// surface's degree in u by one, and outside its workspace the command is not offered.
#[test]
fn the_palette_runs_a_workspace_command() {
    let mut h = harness();
    let (l, m) = h.state().doc.surface_net(0).unwrap().degree;
    h.key_press_modifiers(Modifiers::COMMAND, Key::K);
    h.run();
    h.get_by_label("Command:").type_text("elevate u");
    h.run();
    assert_eq!(h.state().palette_matches(), vec![Command::ElevateU]);
    h.key_press(Key::Enter);
    h.run();
    assert_eq!(h.state().doc.surface_net(0).unwrap().degree, (l + 1, m));
    assert!(h.state().history().can_undo(), "one undo step");
    h.state_mut().run_command(Command::Triangles);
    h.run();
    assert!(!h.state().command_enabled(Command::ElevateU));
    h.state_mut().run_command(Command::ElevateU);
    assert_eq!(h.state().doc.surface_net(0).unwrap().degree, (l + 1, m));
}
