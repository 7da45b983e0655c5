// The panels' building blocks: text and widgets that record where they were drawn (so tests and
// the scripted GUI driver can find and click them) and whether their text was cut. ImGui clips an
// item to its window, or to its table column, without a word; every helper here checks the text it
// drew against that clip rectangle (or, for a label drawn inside a frame, against the frame) and
// records a cut in UiModel::clipped. Tooltips wrap, so they stay on screen.
#pragma once

#include <imgui.h>

#include <string_view>

#include "ui/panels.hpp"

namespace forcelab::ui {

/// Records the last item's rectangle under "kind:name" when it is visible.
void note(UiModel& m, std::string_view kind, std::string_view name);
/// Records a cut when the last item reaches past the clip rectangle it was drawn in (the window's,
/// or the table column's).
void auditItem(UiModel& m, std::string_view what);
/// Records a cut when text `text_w` wide was drawn into `room` (a frame's inside, a column).
void auditFit(UiModel& m, std::string_view what, float text_w, float room);

/// Text, dim text and coloured text, audited.
void text(UiModel& m, const char* fmt, ...) IM_FMTARGS(2);
void dimText(UiModel& m, const char* fmt, ...) IM_FMTARGS(2);
void colorText(UiModel& m, const ImVec4& col, const char* fmt, ...) IM_FMTARGS(3);
/// Wrapped text (never cut: a word longer than the line breaks inside), optionally dim.
void wrapped(const char* fmt, ...) IM_FMTARGS(1);
void dimWrapped(const char* fmt, ...) IM_FMTARGS(1);
/// The colour of dim text.
const ImVec4& dimColor();

/// A button or checkbox, noted under `id` ("button:export CSV") and audited.
bool button(UiModel& m, std::string_view id, const char* label);
bool smallButton(UiModel& m, std::string_view id, const char* label);
bool checkbox(UiModel& m, std::string_view id, const char* label, bool* v);
/// A desktop request's button, from its row of desk::kRequests (id, label, tooltip); `label`
/// overrides the row's (a pause button that reads "resume").
bool requestButton(UiModel& m, const desk::RequestInfo& r, const char* label = nullptr);
/// A table's header row (TableHeadersRow), with each header's label audited against its column.
void headerRow(UiModel& m, std::string_view table);

/// A tooltip (call it when the item is hovered): wrapped, so it stays on screen; one that does
/// not is recorded in m.clipped as "tooltip".
void tipOnHover(UiModel& m, const char* fmt, ...) IM_FMTARGS(2);
/// Begins / ends a wrapped tooltip (BeginTooltip with a wrap width a fraction of the display);
/// endTip audits it as tipOnHover does when given the model.
void beginTip();
void endTip(UiModel* m = nullptr);

/// SameLine() when an item `w` wide still fits on this line; otherwise the next item starts a new
/// line. True when it stayed on the line.
bool sameLineIfFits(float w);

/// A deflection in [-1, 1] as a bar that grows from the centre: empty at zero, full to one side
/// at +-1, with `label` on it.
void centredBar(UiModel& m, std::string_view what, double v, const char* label, float width);

}  // namespace forcelab::ui
