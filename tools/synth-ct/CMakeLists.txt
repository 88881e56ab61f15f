idem_tool(synth-ct SOURCES main.cpp DEPENDS idem::image)
