// The C++ half of the Java interop test (java_interop.cmake):
//   lcm_java_interop write DIR   writes cpp_<type>.bin of the samples, prints their dump
//   lcm_java_interop check DIR   decodes java_<type>.bin (what LcmInterop.java encoded),
//                                prints their dump; exit 1 when a file does not decode or
//                                its bytes differ from the C++ encoding
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

#include "lcm_samples.hpp"

namespace {

using namespace rail_planner_lcm;

template <typename Message>
bool writeSample(const std::string& dir, const Message& msg) {
  const auto bytes = test::encoded(msg);
  std::ofstream out(dir + "/cpp_" + Message::getTypeName() + ".bin", std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::cout << test::dump(msg);
  return !bytes.empty() && out.good();
}

template <typename Message>
bool checkJava(const std::string& dir, const Message& sample) {
  const std::string path = dir + "/java_" + Message::getTypeName() + ".bin";
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Message msg;
  if (bytes.empty() || msg.decode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size())) {
    std::cerr << path << ": does not decode as " << Message::getTypeName() << "\n";
    return false;
  }
  std::cout << test::dump(msg);
  if (bytes != test::encoded(sample)) {
    std::cerr << path << ": Java's bytes differ from C++'s\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[1]) != "write" && std::string(argv[1]) != "check")) {
    std::cerr << "usage: lcm_java_interop write|check DIR\n";
    return 2;
  }
  const std::string dir = argv[2];
  if (std::string(argv[1]) == "write") {
    const bool ok = writeSample(dir, test::sampleRobotState()) && writeSample(dir, test::sampleReservation()) &&
                    writeSample(dir, test::sampleTdoaCycle());
    return ok ? 0 : 1;
  }
  const bool state = checkJava(dir, test::sampleRobotState());
  const bool reservation = checkJava(dir, test::sampleReservation());
  const bool cycle = checkJava(dir, test::sampleTdoaCycle());
  return state && reservation && cycle ? 0 : 1;
}
