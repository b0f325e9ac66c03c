#pragma once
// Drawing with gnuplot: a folder of data and .gp scripts, each script run in that folder, its
// PNG and SVG next to it; the scripts stay, so a user can edit one and run it again.

#include <filesystem>
#include <map>
#include <string>

namespace gearsim::sim {

/// Writes `files` (name -> content) into `folder`, each atomically, then runs `gnuplot NAME` in
/// `folder` for every name ending in .gp, gnuplot's own notes going to folder/gnuplot.log.
/// Returns what went wrong (gnuplot missing, a script that failed), empty when all were drawn;
/// the files are written either way.
std::string DrawWithGnuplot(const std::filesystem::path& folder,
                            const std::map<std::string, std::string>& files);

/// `text` as a single-quoted gnuplot string ('' stands for a quote inside).
std::string GnuplotQuoted(const std::string& text);

}  // namespace gearsim::sim
