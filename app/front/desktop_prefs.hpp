// What the desktop app keeps between sessions: the window's layout (the left column's width and
// the plots' share of the height, as the splitters left them), in one small file of key = value
// lines, $XDG_CONFIG_HOME/forcelab/desktop.ini ($HOME/.config/forcelab/desktop.ini without it).
#pragma once

#ifdef FORCELAB_HAVE_UI

#include <string>

#include "ui/panels.hpp"

namespace forcelab::app {

/// The file's path; empty when neither XDG_CONFIG_HOME nor HOME is set (nothing is kept then).
std::string desktopPrefsPath();

/// The layout in `path`. A missing file gives the defaults; an unreadable file, an unknown key or
/// a value out of range gives the default for it and one line in `warning` naming the file and
/// the line. Never fails.
ui::LayoutPrefs loadLayoutPrefs(const std::string& path, std::string& warning);

/// Writes the layout (atomically, creating the folder). False with `err` naming the file.
bool saveLayoutPrefs(const std::string& path, const ui::LayoutPrefs& p, std::string& err);

}  // namespace forcelab::app

#endif
