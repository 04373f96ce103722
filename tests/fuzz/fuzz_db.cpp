// Fuzzes the database loader. Mutated files almost never keep a valid checksum, so each input is
// tried twice: as it is (the header and checksum checks) and with its checksum recomputed (so the
// fuzzer reaches the section and metadata parsing behind it). Only s2m::error may escape.
#include <s2m/db/database_file.hpp>

#include <cstdint>
#include <cstring>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        (void)s2m::load_database(bytes, "fuzz.s2mdb");
    } catch (const s2m::error&) {
    }
    if (bytes.size() >= s2m::db_format::header_size) {
        const std::uint64_t sum = XXH3_64bits(bytes.data() + 32, bytes.size() - 32);
        std::memcpy(bytes.data() + 24, &sum, 8);
        const std::uint64_t payload = bytes.size() - 32;
        std::memcpy(bytes.data() + 16, &payload, 8);
        try {
            (void)s2m::load_database(bytes, "fuzz.s2mdb");
        } catch (const s2m::error&) {
        }
    }
    return 0;
}
