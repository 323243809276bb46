// Figures of the radio layer (library rs_radio_plots, above rs_viz; rs_radio itself draws
// nothing): the distance model (paper Fig. 3 style), RSS heatmaps and the radio map coverage.
#pragma once

#include <string>
#include <vector>

#include "pipeline/io/map_server.h"
#include "pipeline/radio/model.h"
#include "pipeline/radio/radio_map.h"

namespace rs::radio {

// PNG of the bins' mean +- std and the fitted lookup against similarity (like paper Fig. 3).
void SaveModelPlot(const std::string& path, const RadioModel& model);

// Writes heatmap_<k>_<technology>.png (with its grid .pgm + .yaml) for the ranked
// transmitters and coverage_<technology>.png into `dir` (created if needed); with `map_grid`
// (the occupancy map's map.yaml, ReadMapServerGrid) also heatmap_<k>_<technology>_on_map.pgm
// + .yaml, the heatmap resampled onto exactly that grid. Returns the written paths.
std::vector<std::string> SaveRadioMapPlots(const std::string& dir, const RadioMap& map,
                                           const RadioMapOptions& options,
                                           const MapServerGrid* map_grid = nullptr);

}  // namespace rs::radio
