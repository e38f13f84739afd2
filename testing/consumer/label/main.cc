// Links foothold::label from the installed package: binds the label server (cpp-httplib) to a
// free loopback port and prints the files the page needs.
#include <foothold/foothold.h>

#include <iostream>

int main() {
  foothold::LabelServerOptions options;
  options.port = 0;  // Any free port.
  foothold::LabelServer server(options);
  std::cout << "label server bound: " << (server.port() > 0 ? "yes" : "no") << "\n";
  for (const std::string_view file : foothold::RequiredWebFiles()) std::cout << file << "\n";
}
