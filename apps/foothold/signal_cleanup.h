#pragma once
// SIGINT and SIGTERM during a command that builds an output folder (StagedFolder): the folder
// under construction is removed before the process ends.

namespace foothold::cli {

/// From now on SIGINT and SIGTERM end the process with status 128 + the signal's number after
/// RemoveStagedFolders, instead of leaving a ".NAME.partial-PID" folder behind. Call it before
/// the command starts any thread (the signals are blocked in every thread and taken by one that
/// waits for them). Calling it again does nothing.
void RemoveStagedFoldersOnSignal();

}  // namespace foothold::cli
