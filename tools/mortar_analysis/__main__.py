"""``python3 -m mortar_analysis``"""
import sys

from .cli import main

sys.exit(main())
