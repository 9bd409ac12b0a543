name: latin1
description: café
