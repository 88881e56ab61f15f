idem_tool(segment SOURCES main.cpp DEPENDS idem::image)
