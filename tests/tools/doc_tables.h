// The parameter tables of docs/, generated from the sensor parameter schemas
// (sensor_models/rig/parameter_schema.h). Each table sits in its Markdown file between
//
//   <!-- parameter-table: NAME -->
//   ...
//   <!-- end parameter-table -->
//
// where NAME is a sensor type (tof, thermal, structured_light: every key of that type with its
// default, allowed values, meaning and source) or `camera` (the keys every preset has). The same
// code runs in tofir_doc_tables (which writes or checks the files; the ctest
// docs_parameter_tables checks them) and in the tests.
#pragma once

#include <string>
#include <vector>

namespace tofir::testing {

// The Markdown files with generated tables, relative to the repository root.
const std::vector<std::string>& DocTableFiles();

// The table NAME as Markdown (lines ending in '\n'); a core::Error for an unknown name.
std::string ParameterTableMarkdown(const std::string& name);

// `text` with every marked table replaced by its generated form. `problems` (when not null)
// gets one line per table that differed, "FILE:LINE: ...", and one per malformed marker.
std::string RegenerateDocTables(const std::string& text, const std::string& file,
                                std::vector<std::string>* problems);

// The command that rewrites the tables, for messages.
std::string RegenerateDocTablesCommand();

}  // namespace tofir::testing
