// The text readers from hostile bytes, one target each (FUZZ_READER picks it at compile time):
// scenario (TOML), platform (TOML), calibration (TOML), sweep (TOML), work trace (CBOR), case
// result (JSON), results file as a calibration reference (JSON), reference table (TOML), the
// subimage cache's body (binary). Each must take any bytes and either read them or throw an
// exception naming the problem.
#include "compositing/sparse_image.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "tools/run/sweep_file.hpp"
#include "tools/study/case_setup.hpp"
#include "tools/study/reference_table.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/trace_io.hpp"

#include <exception>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace sortlast;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
#if FUZZ_READER == 1
    app::load_scenario(fuzz::write_input("scenario.toml", data, size));
#elif FUZZ_READER == 2
    sim::load_platform(fuzz::write_input("platform.toml", data, size),
                       SORTLAST_SOURCE_DIR "/platforms");
#elif FUZZ_READER == 3
    sim::load_calibration(fuzz::write_input("calibration.toml", data, size));
#elif FUZZ_READER == 4
    // the seeds' base scenario, beside the sweep file (a sweep names it relative to itself)
    static const bool base = std::filesystem::copy_file(
        SORTLAST_SOURCE_DIR "/tests/data/small_belly.toml", fuzz::scratch() / "base.toml",
        std::filesystem::copy_options::overwrite_existing);
    (void)base;
    app::load_sweep(fuzz::write_input("sweep.toml", data, size));
#elif FUZZ_READER == 5
    // a work trace's body (after checked_file.hpp's checksum line, which no fuzzed byte passes):
    // the CBOR document: its columns and rows
    app::trace_from_body(nlohmann::json::from_cbor(data, data + size), "fuzz");
#elif FUZZ_READER == 6
    app::read_case_document(fuzz::write_input("case.json", data, size));
#elif FUZZ_READER == 7
    app::reference_from_results(fuzz::write_input("results.json", data, size));
#elif FUZZ_READER == 8
    app::load_reference(fuzz::write_input("reference.toml", data, size));
#elif FUZZ_READER == 9
    // a subimage cache entry's body (after checked_file.hpp's checksum line): subimages in a row
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    while (in.peek() != std::char_traits<char>::eof())
      SparseSubimage::read(in);
#else
#error "FUZZ_READER: 1 to 9"
#endif
  } catch (const std::exception&) {
    // refused with a reason
  }
  return 0;
}
